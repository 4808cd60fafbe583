<?xml version="1.0"?>
<!-- tests/codegen/axes_specs: a Cartesian gantry, prismatic joints along the base x, y and z
     axes: three task axes x, y, z with J = I and Lambda = M = diag(mx + my + mz, my + mz, mz),
     decoupled. The z slider is the one of slider_z.urdf (25/24 kg); the x and y carriages are
     light 0.1 m cubes (1 g), so every axis' mass is within 0.2 % of the slider's. Cube inertia
     m a^2 / 6. -->
<robot name="gantry_xyz">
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
      <mass value="0.001"/>
      <inertia ixx="1.6666666666667e-06" ixy="0" ixz="0" iyy="1.6666666666667e-06" iyz="0" izz="1.6666666666667e-06"/>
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
      <mass value="0.001"/>
      <inertia ixx="1.6666666666667e-06" ixy="0" ixz="0" iyy="1.6666666666667e-06" iyz="0" izz="1.6666666666667e-06"/>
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
      <mass value="1.0416666666666667"/>
      <inertia ixx="0.0017361111111111" ixy="0" ixz="0" iyy="0.0017361111111111" iyz="0" izz="0.0017361111111111"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="slider"/>
    <child link="tool"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
