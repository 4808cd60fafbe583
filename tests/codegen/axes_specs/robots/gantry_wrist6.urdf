<?xml version="1.0"?>
<!-- tests/codegen/axes_specs: a Cartesian gantry (prismatic joints along the base x, y, z) carrying
     a spherical wrist (revolute joints about the base z, then the rotated y, then the rotated x:
     Z-Y-X), whose three axes and the tool point meet at the wrist centre. Six task axes x, y, z,
     rx, ry, rz. Every wrist body has its centre of mass at the wrist centre and an isotropic
     inertia (solid spheres, 2/5 m r^2), the carriages are cubes (m a^2 / 6); so J = diag(I,
     [z4 z5 z6]) and M = diag(mx + .. + m6, my + .. + m6, mz + .. + m6, M_w) with
     M_w(a, b) = sum over k >= max(a, b) of i_k z_a . z_b (the closed form of test_axes.cpp). -->
<robot name="gantry_wrist6">
  <link name="base"/>
  <joint name="qx" type="prismatic">
    <parent link="base"/>
    <child link="carriage_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="150"/>
  </joint>
  <link name="carriage_x">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.013333333333333" ixy="0" ixz="0" iyy="0.013333333333333" iyz="0" izz="0.013333333333333"/>
    </inertial>
  </link>
  <joint name="qy" type="prismatic">
    <parent link="carriage_x"/>
    <child link="carriage_y"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="150"/>
  </joint>
  <link name="carriage_y">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="qz" type="prismatic">
    <parent link="carriage_y"/>
    <child link="slider"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" velocity="1" effort="150"/>
  </joint>
  <link name="slider">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0016666666666667" ixy="0" ixz="0" iyy="0.0016666666666667" iyz="0" izz="0.0016666666666667"/>
    </inertial>
  </link>
  <joint name="q4" type="revolute">
    <parent link="slider"/>
    <child link="wrist_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0" upper="3.0" velocity="1" effort="20"/>
  </joint>
  <link name="wrist_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="q5" type="revolute">
    <parent link="wrist_1"/>
    <child link="wrist_2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" velocity="1" effort="20"/>
  </joint>
  <link name="wrist_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="q6" type="revolute">
    <parent link="wrist_2"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.0" upper="3.0" velocity="1" effort="20"/>
  </joint>
  <link name="flange">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="flange"/>
    <child link="tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
