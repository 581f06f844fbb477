# The Unimation Puma 560, Peter Corke's model in the Robotics Toolbox for Python (standard DH),
# rigid-body parameters only: link masses, centres of mass and inertias about the CoM. The toolbox's
# motor inertia Jm, gear ratios G, viscous friction B and Coulomb friction Tc are left out, so these
# are the torques at the joints of the bare linkage (what Pinocchio and the toolbox's rne compute
# for the same rigid bodies).
name: Puma 560
source: >-
  P. Corke and B. Armstrong-Hélouvry, "A search for consensus among model parameters reported for the
  PUMA 560 robot", Proc. IEEE ICRA 1994, pp. 1608-1613; as published in the Robotics Toolbox for
  Python, roboticstoolbox/models/DH/Puma560.py (petercorke/robotics-toolbox-python, v1.5.0): DH rows
  d, a, alpha, link masses m, CoMs r and inertias I (order Ixx, Iyy, Izz, Ixy, Iyz, Ixz) copied as
  given; the first row's d includes the toolbox's 26.45 inch pedestal.
convention: standard
gravity: [0, 0, -9.81]
joints:
  # Armstrong found no mass for link 1 (it does not enter tau1 once its inertia is taken about the
  # link frame), so m1 = 0 with only Iyy: the loader warns that [0, 0.35, 0] breaks the triangle
  # inequality of a real body, and so do link 3's published moments (0.0125 + 0.066 < 0.086).
  # That is the published model; fine.
  - name: j1
    type: revolute
    d: 26.45 * 0.0254
    alpha: pi/2
    mass: 0
    com: [0, 0, 0]
    inertia: [0, 0.35, 0, 0, 0, 0]
    accept: [triangle-inequality]  # published: link 1's inertia is only its moment about the joint axis
  - name: j2
    type: revolute
    a: 0.4318
    mass: 17.4
    com: [-0.3638, 0.006, 0.2275]
    inertia: [0.13, 0.524, 0.539, 0, 0, 0]
  - name: j3
    type: revolute
    d: 0.15005
    a: 0.0203
    alpha: -pi/2
    mass: 4.8
    com: [-0.0203, -0.0141, 0.070]
    inertia: [0.066, 0.086, 0.0125, 0, 0, 0]
    accept: [triangle-inequality]  # published values (Armstrong et al.), kept as measured
  - name: j4
    type: revolute
    d: 0.4318
    alpha: pi/2
    mass: 0.82
    com: [0, 0.019, 0]
    inertia: [1.8e-3, 1.3e-3, 1.8e-3, 0, 0, 0]
  - name: j5
    type: revolute
    alpha: -pi/2
    mass: 0.34
    com: [0, 0, 0]
    inertia: [0.3e-3, 0.4e-3, 0.3e-3, 0, 0, 0]
  - name: j6
    type: revolute
    mass: 0.09
    com: [0, 0, 0.032]
    inertia: [0.15e-3, 0.15e-3, 0.04e-3, 0, 0, 0]
states:
  # The toolbox's named configurations, at rest and moving.
  - name: qz (zero angles, at rest)
    q: [0, 0, 0, 0, 0, 0]
    expect:   # Pinocchio 4.1 on a model built from these DH rows (bench/peers.py); the Robotics
              # Toolbox's own Puma560 model (Jm, B, Tc zeroed, G = 1) agrees to 1e-12
      no_gravity: [0, 0, 0, 0, 0, 0]
      gravity: [0, 37.48366665, 0.24892874999999998, 0, 0, 0]
  - name: qr (ready, at rest)
    q: [0, pi/2, -pi/2, 0, 0, 0]
    expect:
      no_gravity: [0, 0, 0, 0, 0, 0]
      gravity: [0, -0.7752352499999976, 0.24892874999999998, 0, 0, 0]
  - name: qn (nominal, moving)
    q: [0, pi/4, -pi, 0, pi/4, 0]
    qd: [0.5, -0.4, 0.3, 1.0, -0.8, 1.2]
    qdd: [1.0, 0.5, -0.5, 2.0, 1.0, -1.0]
    expect:
      no_gravity: [2.902891132248878, 0.5645692273177493, -0.056523876335461035, 0.00035976244200485656, 0.000703642374325751, 1.8367532368146486e-05]
      gravity: [2.9028911322488775, 32.204449605674874, 5.978614146675051, 0.0003597624420048646, 0.028956442374325743, 1.8367532368146486e-05]
