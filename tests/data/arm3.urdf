<?xml version="1.0"?>
<!-- A 3-joint arm for the tests: a continuous joint, a revolute joint about a tilted axis with a
     rotated origin, a prismatic joint along an axis given unnormalised, and inertial frames that
     are rotated against their links. Meshes are named but never opened. -->
<robot name="arm3">
  <link name="base">
    <inertial>
      <mass value="5.0"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.02 -0.01 0.15" rpy="0.1 0.2 -0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.031" ixy="0.001" ixz="-0.002" iyy="0.029" iyz="0.0005" izz="0.012"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://arm3/meshes/upper.stl"/>
      </geometry>
    </visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.05 0.02 0.4" rpy="0.3 -0.2 0.1"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.18 0 0.01" rpy="0 1.5707963267948966 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.011" iyz="0" izz="0.0105"/>
    </inertial>
    <collision>
      <geometry>
        <mesh filename="file:///nonexistent/fore.dae"/>
      </geometry>
    </collision>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="fore"/>
    <child link="rod"/>
    <origin xyz="0.35 0 0" rpy="0 0 0.5"/>
    <axis xyz="3 0 -4"/>
    <limit lower="0" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <link name="rod">
    <inertial>
      <origin xyz="0.01 0.02 -0.05" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0008" ixy="0.0001" ixz="0" iyy="0.0009" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
</robot>
