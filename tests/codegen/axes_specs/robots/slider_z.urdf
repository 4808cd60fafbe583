<?xml version="1.0"?>
<!-- tests/codegen/axes_specs: one prismatic joint along the base z axis: one task axis z.
     The slider is a 0.1 m aluminium-like cube of the paper's z-axis task-space mass,
     Lambda_zz = 25/24 kg (eq 29 at q = (60 deg, -120 deg)); cube inertia m a^2 / 6. -->
<robot name="slider_z">
  <link name="base"/>
  <joint name="qz" type="prismatic">
    <parent link="base"/>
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
