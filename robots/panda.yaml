# The Franka Emika Panda, a 7-joint arm, with the rigid-body parameters identified by Gaz et al.
# Modified DH (Craig), as in Franka's documentation: each row's a and alpha are Craig's a_{i-1},
# alpha_{i-1}. Link frames are the DH frames of that table up to joint 7; the fixed flange
# (d = 0.107 m along z7) carries no mass of its own, so it is not a row here (the Robotics Toolbox
# folds it into d7 and shifts c7 by -0.107 m, which gives the same torques).
name: Franka Emika Panda
source: >-
  C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano and A. De Luca, "Dynamic Identification of the
  Franka Emika Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based Optimization",
  IEEE Robotics and Automation Letters 4(4), 2019, pp. 4147-4154, supplementary material tables VIII
  and IX (masses, CoMs in the link frames, inertias about the CoM with link-frame axes), as published
  in marcocognetti/FrankaEmikaPandaDynModel, matlab/ConvertDynPars2VREP/DynPars2VREP.m (inertia rows
  there are Ixx, Ixy, Ixz, Iyy, Iyz, Izz; re-ordered here to Ixx, Iyy, Izz, Ixy, Iyz, Ixz) with
  Franka's modified DH table (matlab/utils/Load_Franka_DH.m). The same numbers are in the Robotics
  Toolbox for Python's models/DH/Panda.py. Friction is left out.
convention: modified
gravity: [0, 0, -9.81]
joints:
  - name: j1
    type: revolute
    d: 0.333
    mass: 4.970684
    com: [3.875e-03, 2.081e-03, 0]
    inertia: [7.0337e-01, 7.0661e-01, 9.1170e-03, -1.3900e-04, 1.9169e-02, 6.7720e-03]
  - name: j2
    type: revolute
    alpha: -pi/2
    mass: 0.646926
    com: [-3.141e-03, -2.872e-02, 3.495e-03]
    inertia: [7.9620e-03, 2.8110e-02, 2.5995e-02, -3.9250e-03, 7.0400e-04, 1.0254e-02]
  - name: j3
    type: revolute
    d: 0.316
    alpha: pi/2
    mass: 3.228604
    com: [2.7518e-02, 3.9252e-02, -6.6502e-02]
    inertia: [3.7242e-02, 3.6155e-02, 1.0830e-02, -4.7610e-03, -1.2805e-02, -1.1396e-02]
  - name: j4
    type: revolute
    a: 0.0825
    alpha: pi/2
    mass: 3.587895
    com: [-5.317e-02, 1.04419e-01, 2.7454e-02]
    inertia: [2.5853e-02, 1.9552e-02, 2.8323e-02, 7.7960e-03, 8.6410e-03, -1.3320e-03]
  - name: j5
    type: revolute
    a: -0.0825
    d: 0.384
    alpha: -pi/2
    mass: 1.225946
    com: [-1.1953e-02, 4.1065e-02, -3.8437e-02]
    inertia: [3.5549e-02, 2.9474e-02, 8.6270e-03, -2.1170e-03, 2.2900e-04, -4.0370e-03]
  - name: j6
    type: revolute
    alpha: pi/2
    mass: 1.666555
    com: [6.0149e-02, -1.4117e-02, -1.0517e-02]
    inertia: [1.9640e-03, 4.3540e-03, 5.4330e-03, 1.0900e-04, 3.4100e-04, -1.1580e-03]
  - name: j7
    type: revolute
    a: 0.088
    alpha: pi/2
    mass: 7.35522e-01
    com: [1.0517e-02, -4.252e-03, 6.1597e-02]
    inertia: [1.2516e-02, 1.0027e-02, 4.8150e-03, -4.2800e-04, -7.4100e-04, -1.1960e-03]
states:
  - name: qz (zero angles, at rest)
    q: [0, 0, 0, 0, 0, 0, 0]
    expect:   # Pinocchio 4.1 on a model built from these DH rows (bench/peers.py); the Robotics
              # Toolbox's own Panda model (Jm, B, Tc zeroed, G = 1) agrees to 1e-12
      no_gravity: [0, 0, 0, 0, 0, 0, 0]
      gravity: [0, -3.43443190768947, 0, -3.2572238119623904, 0, 1.69421679855189, 0]
  - name: qr (ready, at rest)
    q: [0, -0.3, 0, -2.2, 0, 2.0, pi/4]
    expect:
      no_gravity: [0, 0, 0, 0, 0, 0, 0]
      gravity: [0, -16.719976917126324, -0.2691462062321735, 19.326841057405126, 0.5998087009093622, 1.752635760068288, -0.0031911460905683837]
  - name: qr (ready, moving)
    q: [0, -0.3, 0, -2.2, 0, 2.0, pi/4]
    qd: [0.3, -0.2, 0.4, 0.5, -0.6, 0.7, 1.0]
    qdd: [1.0, -0.5, 0.8, 0.3, -1.2, 0.6, 2.0]
    expect:
      no_gravity: [1.6913512955792585, -1.8341230238683517, 1.9027968268584947, 0.5486886014286013, -0.022609503063816178, 0.0822258875847933, -0.012961751426163522]
      gravity: [1.6913512955792587, -18.554099940994675, 1.6336506206263213, 19.87552965883373, 0.5771991978455462, 1.834861647653082, -0.016152897516731907]
