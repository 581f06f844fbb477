# Exercise 2 of the course "Robot Dynamics and Control" (Università di Genova), assignment 2:
# a planar RR arm moving in the vertical x-y plane, gravity along -y.
name: RR planar arm (exercise 2)
source: >-
  Robot Dynamics and Control, assignment 2, exercise 2 (Università degli Studi di Genova, 2022):
  link lengths, masses, CoM positions and inertias as given in the exercise text.
convention: standard
gravity: [0, -9.81, 0]
joints:
  # Standard DH: link frame i sits at the far end of link i, x_i along the link, z_i normal to the
  # plane; so the CoM, half-way back along the link, is at -l/2 on x_i.
  - name: j1
    type: revolute
    a: 1.0
    mass: 22
    com: [-0.5, 0, 0]
    inertia: [0, 0, 0.4]       # planar link: only the moment about the joint axis is given
    accept: [triangle-inequality]  # planar textbook link (only Izz is given)
  - name: j2
    type: revolute
    a: 0.8
    mass: 19
    com: [-0.4, 0, 0]
    inertia: [0, 0, 0.3]
    accept: [triangle-inequality]  # planar textbook link (only Izz is given)
states:
  - name: "2.1"
    q: [pi/9, 2*pi/9]
    qd: [0.2, 0.15]
    qdd: [0.1, 0.085]
    expect:   # Pinocchio 4.1 on a model built from these DH rows, and the closed-form Lagrange model of the 2R arm (see tests/test_pinocchio.py, tests/test_closed_form.py)
      no_gravity: [4.364124432522246, 1.3955012101151312]
      gravity: [318.1936627298151, 38.67350121011514]
  - name: "2.2"
    q: [pi/2, pi/4]
    qd: [-0.8, 0.35]
    qdd: [-0.4, 0.1]
    expect:   # Pinocchio 4.1 on a model built from these DH rows, and the closed-form Lagrange model of the 2R arm (see tests/test_pinocchio.py, tests/test_closed_form.py)
      no_gravity: [-12.372678028467167, 0.28776276888426255]
      gravity: [-65.09173120661137, -52.43129040925997]
