<?xml version="1.0"?>
<!-- fixed_tool.urdf with its fixed links merged by hand:
     link1 + extension: mass 1.5 + 0.5 = 2, both CoMs at x = 0.2 (the extension's origin), so the
       inertias simply add: diag(0.005, 0.022, 0.023);
     j2 now hangs on link1: origin 0.2 + 0.3 = 0.5 along x, same rpy (the extension is not turned);
     link2 + tool: the tool frame is Rz(90 deg) at (1, 0, 0), so the tool CoM (0, -0.5, 0) is at
       (1.5, 0, 0) in link2, and its inertia turns to [[0.002, -0.0005, 0], [-0.0005, 0.001, 0],
       [0, 0, 0.003]]; mass 2, CoM (1, 0, 0), each CoM 0.5 m away: + 2 * 1 * 0.25 * diag(0, 1, 1):
       ixx = 0.01 + 0.002 = 0.012, iyy = 0.1 + 0.001 + 0.5 = 0.601, izz = 0.1 + 0.003 + 0.5 = 0.603,
       ixy = -0.0005;
     the sensor frame has no mass; the base (world + base) is fixed and carries no dynamics. -->
<robot name="fixed_tool_merged">
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.022" iyz="0" izz="0.023"/>
    </inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="100" velocity="5"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.012" ixy="-0.0005" ixz="0" iyy="0.601" iyz="0" izz="0.603"/>
    </inertial>
  </link>
</robot>
