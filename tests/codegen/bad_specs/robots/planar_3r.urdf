<?xml version="1.0"?>
<!-- tests/codegen/bad_specs: three joints about -y: redundant for two task axes -->
<robot name="lee_yae_2link">
  <link name="base"/>
  <joint name="q1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" velocity="10" effort="150"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0833333333333333" iyz="0" izz="0.0833333333333333"/>
    </inertial>
  </link>
  <joint name="q2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="2 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" velocity="10" effort="150"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0833333333333333" iyz="0" izz="0.0833333333333333"/>
    </inertial>
  </link>
  <joint name="q3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="2 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" velocity="10" effort="150"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="1 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0833333333333333" iyz="0" izz="0.0833333333333333"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="2 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
