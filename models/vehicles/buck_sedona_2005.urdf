<?xml version="1.0"?>
<!-- crash-test buck with the 2005 Kia Sedona front bumper (bullet, System C). Approximate dimensions (see README.md); mass from SAE 2012-01-0598 Table 2. -->
<robot name="buck_sedona_2005" xmlns:fender="https://github.com/fender/urdf-extension">
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0.6"/>
      <mass value="1794.0"/>
      <inertia ixx="482.4" ixy="0" ixz="0" iyy="2720.9" iyz="0" izz="2994.0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.725"/>
      <geometry><box size="4.8 1.9 0.55"/></geometry>
    </collision>
  </link>
  <link name="front_bumper">
    <collision name="impact_bar">
      <origin xyz="2.4 0 0.5"/>
      <geometry><box size="0.2 1.3 0.14"/></geometry>
    </collision>
    <fender:bumper face="front" reference_height_m="0.5" width_m="1.3"/>
  </link>
  <joint name="front_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="front_bumper"/>
  </joint>
  <link name="rear_bumper">
    <collision name="impact_bar">
      <origin xyz="-2.4 0 0.5"/>
      <geometry><box size="0.2 1.4 0.15"/></geometry>
    </collision>
    <fender:bumper face="rear" reference_height_m="0.5" width_m="1.4"/>
  </link>
  <joint name="rear_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="rear_bumper"/>
  </joint>
  <link name="wheel_fl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.986" ixy="0" ixz="0" iyy="1.643" iyz="0" izz="0.986"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.37" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fl"/>
    <origin xyz="1.6 0.825 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="45328" damping_nspm="2705"/>
  </joint>
  <link name="wheel_fr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.986" ixy="0" ixz="0" iyy="1.643" iyz="0" izz="0.986"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.37" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fr"/>
    <origin xyz="1.6 -0.825 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="45328" damping_nspm="2705"/>
  </joint>
  <link name="wheel_rl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.986" ixy="0" ixz="0" iyy="1.643" iyz="0" izz="0.986"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.37" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rl"/>
    <origin xyz="-1.6 0.825 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="45328" damping_nspm="2705"/>
  </joint>
  <link name="wheel_rr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.986" ixy="0" ixz="0" iyy="1.643" iyz="0" izz="0.986"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.37" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rr"/>
    <origin xyz="-1.6 -0.825 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="45328" damping_nspm="2705"/>
  </joint>
</robot>
