# Exercise 4 of the course "Robot Dynamics and Control", assignment 2: a spatial RRR arm with a
# vertical first joint, gravity along -z0, and the report's standard DH table.
name: RRR arm (exercise 4)
source: >-
  Robot Dynamics and Control, assignment 2, exercise 4 (Università degli Studi di Genova, 2022):
  DH table (theta_i, 0, l_i, alpha_i) with l = (1.0, 0.8, 0.35) m, alpha_1 = 90 deg; masses, CoMs and
  inertias as given in the exercise text.
convention: standard
gravity: [0, 0, -9.81]
joints:
  # Link frame i is at the far end of link i with x_i along it: each CoM is at -l_i/2 on x_i.
  - name: j1
    type: revolute
    a: 1.0
    alpha: 90 deg
    mass: 20
    com: [-0.5, 0, 0]
    inertia: [0.2, 0.8, 0.2]   # y1 is vertical (alpha_1 = 90 deg), parallel to joint 1's axis
    accept: [triangle-inequality]  # as the exercise gives it (a real body has I1 + I2 >= I3)
  - name: j2
    type: revolute
    a: 0.8
    mass: 20
    com: [-0.4, 0, 0]
    inertia: [0.2, 0.2, 0.8]   # z2 is parallel to joint 2's axis (z1)
    accept: [triangle-inequality]  # as the exercise gives it (a real body has I1 + I2 >= I3)
  - name: j3
    type: revolute
    a: 0.35
    mass: 6
    com: [-0.175, 0, 0]
    inertia: [0.08, 0.08, 0.1]
states:
  - name: "4.1"
    q: [pi/9, 2*pi/9, pi/18]
    qd: [0.2, 0.15, -0.2]
    qdd: [0.1, 0.085, 0]
    expect:   # Pinocchio 4.1 on a model built from these DH rows (see tests/test_pinocchio.py)
      no_gravity: [5.112778104224055, 1.371227809401892, 0.15322629861109802]
      gravity: [5.112778104224055, 104.18293021654193, 6.774260072187296]
