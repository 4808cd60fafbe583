<?xml version="1.0"?>
<!-- The paper's 2-link arm (Lee and Yae, section V): links of l = 2 m, m = 1 kg, centre of mass
     at lc = 1 m, I = 1/12 kg m^2 about the joint axis. The arm moves in the root frame's x-z
     plane; both joints turn about -y, so q = 0 points along +x and positive q lifts the arm
     towards +z (the paper's x = l c1 + l c12, z = l s1 + l s12). The planar arm needs only the
     moment about y; the others are those of a thin rod (1e-3 along it). Limits: +-pi, 10 rad/s,
     150 N m (the specs' tau_max_n_m). -->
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
  <joint name="tool" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="2 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>
</robot>
