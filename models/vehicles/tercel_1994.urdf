<?xml version="1.0"?>
<!-- 1994 Toyota Tercel (target, System A). Approximate dimensions (see README.md); mass from SAE 2012-01-0598 Table 2. -->
<robot name="tercel_1994" xmlns:fender="https://github.com/fender/urdf-extension">
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0.52"/>
      <mass value="897.0"/>
      <inertia ixx="232.7" ixy="0" ixz="0" iyy="983.5" iyz="0" izz="1025.5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.8"/>
      <geometry><box size="3.92 1.62 1.1"/></geometry>
    </collision>
  </link>
  <link name="front_bumper">
    <collision name="impact_bar">
      <origin xyz="1.96 0 0.47"/>
      <geometry><box size="0.2 1.3 0.12"/></geometry>
    </collision>
    <fender:bumper face="front" reference_height_m="0.47" width_m="1.3"/>
  </link>
  <joint name="front_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="front_bumper"/>
  </joint>
  <link name="rear_bumper">
    <!-- Steel impact bar, 12 cm high; its rear face 3.8 cm ahead of the cover supports. -->
    <collision name="impact_bar">
      <origin xyz="-1.941 0 0.48"/>
      <geometry><box size="0.162 1.3 0.12"/></geometry>
    </collision>
    <!-- The two inboard cover supports welded to the bar's rear upper surface, extending 3.8 cm
         rearward (paper, Figure 2): the first hard contact. Their top is 6 cm below the top of
         the Express van's face bar (Figure 27 discussion). -->
    <collision name="cover_support_left">
      <origin xyz="-2.035 0.3 0.52"/>
      <geometry><box size="0.05 0.08 0.04"/></geometry>
    </collision>
    <collision name="cover_support_right">
      <origin xyz="-2.035 -0.3 0.52"/>
      <geometry><box size="0.05 0.08 0.04"/></geometry>
    </collision>
    <fender:bumper face="rear" reference_height_m="0.48" width_m="1.3"/>
  </link>
  <joint name="rear_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="rear_bumper"/>
  </joint>
  <link name="wheel_fl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.564" ixy="0" ixz="0" iyy="0.941" iyz="0" izz="0.564"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.28" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fl"/>
    <origin xyz="1.19 0.7 0.28"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="14962" damping_nspm="1099"/>
  </joint>
  <link name="wheel_fr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.564" ixy="0" ixz="0" iyy="0.941" iyz="0" izz="0.564"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.28" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fr"/>
    <origin xyz="1.19 -0.7 0.28"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="14962" damping_nspm="1099"/>
  </joint>
  <link name="wheel_rl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.564" ixy="0" ixz="0" iyy="0.941" iyz="0" izz="0.564"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.28" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rl"/>
    <origin xyz="-1.19 0.7 0.28"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="14962" damping_nspm="1099"/>
  </joint>
  <link name="wheel_rr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.564" ixy="0" ixz="0" iyy="0.941" iyz="0" izz="0.564"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.28" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rr"/>
    <origin xyz="-1.19 -0.7 0.28"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="14962" damping_nspm="1099"/>
  </joint>
</robot>
