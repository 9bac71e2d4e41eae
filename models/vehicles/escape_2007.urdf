<?xml version="1.0"?>
<!-- 2007 Ford Escape (bullet, System B). Approximate dimensions (see README.md); mass from SAE 2012-01-0598 Table 2. -->
<robot name="escape_2007" xmlns:fender="https://github.com/fender/urdf-extension">
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0.65"/>
      <mass value="1410.0"/>
      <inertia ixx="506.8" ixy="0" ixz="0" iyy="1867.6" iyz="0" izz="1882.0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.99"/>
      <geometry><box size="4.24 1.78 1.48"/></geometry>
    </collision>
  </link>
  <link name="front_bumper">
    <collision name="impact_bar">
      <origin xyz="2.12 0 0.5"/>
      <geometry><box size="0.2 1.2 0.14"/></geometry>
    </collision>
    <fender:bumper face="front" reference_height_m="0.5" width_m="1.2"/>
  </link>
  <joint name="front_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="front_bumper"/>
  </joint>
  <link name="rear_bumper">
    <collision name="impact_bar">
      <origin xyz="-2.12 0 0.55"/>
      <geometry><box size="0.2 1.2 0.13"/></geometry>
    </collision>
    <fender:bumper face="rear" reference_height_m="0.55" width_m="1.2"/>
  </link>
  <joint name="rear_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="rear_bumper"/>
  </joint>
  <link name="wheel_fl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.882" ixy="0" ixz="0" iyy="1.470" iyz="0" izz="0.882"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.35" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fl"/>
    <origin xyz="1.31 0.775 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="23518" damping_nspm="1728"/>
  </joint>
  <link name="wheel_fr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.882" ixy="0" ixz="0" iyy="1.470" iyz="0" izz="0.882"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.35" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fr"/>
    <origin xyz="1.31 -0.775 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="23518" damping_nspm="1728"/>
  </joint>
  <link name="wheel_rl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.882" ixy="0" ixz="0" iyy="1.470" iyz="0" izz="0.882"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.35" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rl"/>
    <origin xyz="-1.31 0.775 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="23518" damping_nspm="1728"/>
  </joint>
  <link name="wheel_rr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.882" ixy="0" ixz="0" iyy="1.470" iyz="0" izz="0.882"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.35" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rr"/>
    <origin xyz="-1.31 -0.775 0.35"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="23518" damping_nspm="1728"/>
  </joint>
</robot>
