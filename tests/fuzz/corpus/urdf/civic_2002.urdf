<?xml version="1.0"?>
<!-- 2002 Honda Civic sedan (target, System B). Approximate dimensions (see README.md); mass from SAE 2012-01-0598 Table 2. -->
<robot name="civic_2002" xmlns:fender="https://github.com/fender/urdf-extension">
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0.54"/>
      <mass value="1177.0"/>
      <inertia ixx="340.8" ixy="0" ixz="0" iyy="1502.0" iyz="0" izz="1558.0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.845"/>
      <geometry><box size="4.25 1.7 1.19"/></geometry>
    </collision>
  </link>
  <link name="front_bumper">
    <collision>
      <origin xyz="2.125 0 0.48"/>
      <geometry><box size="0.2 1.3 0.13"/></geometry>
    </collision>
    <fender:bumper face="front" reference_height_m="0.48" width_m="1.3"/>
  </link>
  <joint name="front_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="front_bumper"/>
  </joint>
  <link name="rear_bumper">
    <collision>
      <origin xyz="-2.125 0 0.5"/>
      <geometry><box size="0.2 1.25 0.12"/></geometry>
    </collision>
    <fender:bumper face="rear" reference_height_m="0.5" width_m="1.25"/>
  </link>
  <joint name="rear_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="rear_bumper"/>
  </joint>
  <link name="wheel_fl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.648" ixy="0" ixz="0" iyy="1.080" iyz="0" izz="0.648"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.3" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fl"/>
    <origin xyz="1.31 0.735 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="19632" damping_nspm="1442"/>
  </joint>
  <link name="wheel_fr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.648" ixy="0" ixz="0" iyy="1.080" iyz="0" izz="0.648"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.3" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_fr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_fr"/>
    <origin xyz="1.31 -0.735 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="19632" damping_nspm="1442"/>
  </joint>
  <link name="wheel_rl">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.648" ixy="0" ixz="0" iyy="1.080" iyz="0" izz="0.648"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.3" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rl_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rl"/>
    <origin xyz="-1.31 0.735 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="19632" damping_nspm="1442"/>
  </joint>
  <link name="wheel_rr">
    <inertial>
      <mass value="20.0"/>
      <inertia ixx="0.648" ixy="0" ixz="0" iyy="1.080" iyz="0" izz="0.648"/>
    </inertial>
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.3" length="0.2"/></geometry>
    </collision>
  </link>
  <joint name="wheel_rr_suspension" type="prismatic">
    <parent link="chassis"/>
    <child link="wheel_rr"/>
    <origin xyz="-1.31 -0.735 0.3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="19632" damping_nspm="1442"/>
  </joint>
</robot>
