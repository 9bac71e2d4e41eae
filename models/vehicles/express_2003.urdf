<?xml version="1.0"?>
<!-- 2003 Chevrolet Express van (bullet, System A). Approximate dimensions (see README.md); mass from SAE 2012-01-0598 Table 2. -->
<robot name="express_2003" xmlns:fender="https://github.com/fender/urdf-extension">
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0.72"/>
      <mass value="2373.0"/>
      <inertia ixx="1146.7" ixy="0" ixz="0" iyy="5069.1" iyz="0" izz="5040.9"/>
    </inertial>
    <collision>
      <origin xyz="0 0 1.155"/>
      <geometry><box size="5.49 2.01 1.81"/></geometry>
    </collision>
  </link>
  <link name="front_bumper">
    <!-- Steel face bar, 24 cm high (paper, Figure 27 discussion): the flat lower 19 cm ... -->
    <collision name="face_bar">
      <origin xyz="2.7450 0 0.455"/>
      <geometry><box size="0.2 1.6 0.19"/></geometry>
    </collision>
    <!-- ... and its top 5 cm, where the PP cover sits (paper), leaning back by an estimated 30°
         (the top edge 2.9 cm behind the face). Estimate, not measured. -->
    <collision name="face_bar_top">
      <origin xyz="2.8089 0 0.5625" rpy="0 -0.5236 0"/>
      <geometry><box size="0.05 1.6 0.05774"/></geometry>
    </collision>
    <fender:bumper face="front" reference_height_m="0.48" width_m="1.6"/>
  </link>
  <joint name="front_bumper_mount" type="fixed">
    <parent link="chassis"/>
    <child link="front_bumper"/>
  </joint>
  <link name="rear_bumper">
    <collision name="impact_bar">
      <origin xyz="-2.745 0 0.55"/>
      <geometry><box size="0.2 1.6 0.2"/></geometry>
    </collision>
    <fender:bumper face="rear" reference_height_m="0.55" width_m="1.6"/>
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
    <origin xyz="1.725 0.86 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="33726" damping_nspm="2684"/>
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
    <origin xyz="1.725 -0.86 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="33726" damping_nspm="2684"/>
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
    <origin xyz="-1.725 0.86 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="33726" damping_nspm="2684"/>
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
    <origin xyz="-1.725 -0.86 0.37"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.10" upper="0.10" effort="100000" velocity="10"/>
    <fender:suspension stiffness_npm="33726" damping_nspm="2684"/>
  </joint>
</robot>
