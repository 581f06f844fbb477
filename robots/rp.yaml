# Exercise 3 of the course "Robot Dynamics and Control", assignment 2: a planar RP arm in the
# vertical x-y plane, gravity along -y. The slider moves along link 1; q2 is measured from the end of
# link 1, so the slider frame is 1.0 + q2 from joint 1.
name: RP planar arm (exercise 3)
source: >-
  Robot Dynamics and Control, assignment 2, exercise 3 (Università degli Studi di Genova, 2022):
  link length, masses, CoM positions and inertias as given in the exercise text.
convention: standard
gravity: [0, -9.81, 0]
joints:
  # Joint 2 slides along link 1, so z1 must point along the link: theta = 90 deg makes x1 the
  # in-plane normal of the link and alpha = 90 deg turns z1 onto it. Then y1 is the plane normal.
  - name: j1
    type: revolute
    theta: 90 deg
    alpha: 90 deg
    mass: 10
    com: [0, 0, 0.5]           # half-way along link 1 (along z1)
    inertia: [0, 0.4, 0]       # about the plane normal y1, parallel to joint 1's axis
    accept: [triangle-inequality]  # planar textbook link (only the moment about y1 is given)
  - name: j2
    type: prismatic
    d: 1.0                     # the slider frame is 1.0 + q2 along z1
    mass: 6
    com: [0, 0, 0]
    inertia: [0.3, 0.3, 0.3]
states:
  - name: "3.1"
    q: [pi/9, 0.2]
    qd: [0.08, 0.03]
    qdd: [0.1, 0.01]
    expect:   # Pinocchio 4.1 on a model built from these DH rows, and the closed-form Lagrange model of the RP arm (see tests/test_pinocchio.py, tests/test_closed_form.py)
      no_gravity: [1.21856, 0.013919999999999995]
      gravity: [113.68285224089908, 20.145225636148854]
  - name: "3.2"
    q: [2*pi/3, 0.6]
    qd: [-0.4, -0.08]
    qdd: [-0.1, -0.01]
    expect:   # Pinocchio 4.1 on a model built from these DH rows, and the closed-form Lagrange model of the RP arm (see tests/test_pinocchio.py, tests/test_closed_form.py)
      no_gravity: [-1.2416000000000005, -1.5960000000000005]
      gravity: [-72.85459999999996, 49.37825526675206]
