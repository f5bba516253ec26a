<?xml version="1.0"?>
<!-- spot-gcs model of Boston Dynamics Spot (legs only, no arm). Every number and its source is
     listed in ../README.md. Joint order used by spot_kinematics: FL, FR, RL, RR x (hip_x, hip_y, knee). -->
<robot name="spot">
  <link name="body">
    <inertial>
      <origin xyz="0.006394396536052227 -9.812158532440662e-05 0.0009113792330026627" rpy="0 0 0"/>
      <mass value="32.86"/>
      <!-- a solid 0.84 x 0.24 x 0.17 m box of 32.86 kg (its collision box), m (b^2 + c^2) / 12 etc.;
           spot_macro's isotropic 0.13144 was a placeholder (issue 11) -->
      <inertia ixx="0.236866" ixy="0" ixz="0" iyy="2.011306" iyz="0" izz="2.089896"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.84 0.24 0.17"/></geometry>
    </collision>
  </link>
  <link name="front_left_hip">
    <inertial>
      <origin xyz="-0.005374345928430557 0.012841847725212574 9.875232353806496e-05" rpy="-0.716521349312305 0.02956473059648479 0.03655230014702582"/>
      <mass value="1.68"/>
      <inertia ixx="0.0021147398873455382" ixy="0" ixz="0" iyy="0.0018129577956607131" iyz="0" izz="0.002265435737304666"/>
    </inertial>
  </link>
  <joint name="front_left_hip_x" type="revolute">
    <origin xyz="0.29785 0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="body"/>
    <child link="front_left_hip"/>
    <limit lower="-0.78539816339744827899" upper="0.78539816339744827899" effort="45" velocity="17.647"/>
  </joint>
  <link name="front_left_upper_leg">
    <inertial>
      <origin xyz="0.005142373498529196 -0.0024323679972440004 -0.12100915610790253" rpy="-0.26437828203369795 -0.04853174570753804 0.024046963096353124"/>
      <mass value="2.34"/>
      <inertia ixx="0.02755964961185679" ixy="0" ixz="0" iyy="0.027354914287651046" iyz="0" izz="0.002848145546743553"/>
    </inertial>
    <collision>
      <origin xyz="0.0125 0 -0.16025" rpy="0 -0.077845 0"/>
      <geometry><cylinder radius="0.035" length="0.25147"/></geometry>
    </collision>
  </link>
  <joint name="front_left_hip_y" type="revolute">
    <origin xyz="0 0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="front_left_hip"/>
    <child link="front_left_upper_leg"/>
    <limit lower="-0.89884456477707963539" upper="2.2951079663725435509" effort="45" velocity="17.647"/>
  </joint>
  <link name="front_left_lower_leg">
    <inertial>
      <origin xyz="0.00225794012658298 4.607596201822162e-05 -0.1800822913646698" rpy="-0.007266925694167092 -0.009591807116834161 0.00035255970529224356"/>
      <mass value="0.35"/>
      <inertia ixx="0.003999022654901177" ixy="0" ixz="0" iyy="0.0040503157598010785" iyz="0" izz="0.0001493402097647426"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.15025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.3005"/></geometry>
    </collision>
  </link>
  <joint name="front_left_knee" type="revolute">
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="front_left_upper_leg"/>
    <child link="front_left_lower_leg"/>
    <limit lower="-2.7929" upper="-0.254801" effort="115" velocity="12.0"/>
  </joint>
  <link name="front_left_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.036"/></geometry>
    </collision>
  </link>
  <joint name="front_left_foot_joint" type="fixed">
    <origin xyz="0 0 -0.3365" rpy="0 0 0"/>
    <parent link="front_left_lower_leg"/>
    <child link="front_left_foot"/>
  </joint>
  <link name="front_right_hip">
    <inertial>
      <origin xyz="-0.005374345928430557 -0.012841847725212574 -9.875232353806496e-05" rpy="0.7165213493123055 -0.02956473059648479 0.03655230014702582"/>
      <mass value="1.68"/>
      <inertia ixx="0.0021147398873455382" ixy="0" ixz="0" iyy="0.0018129577956607131" iyz="0" izz="0.002265435737304666"/>
    </inertial>
  </link>
  <joint name="front_right_hip_x" type="revolute">
    <origin xyz="0.29785 -0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="body"/>
    <child link="front_right_hip"/>
    <limit lower="-0.78539816339744827899" upper="0.78539816339744827899" effort="45" velocity="17.647"/>
  </joint>
  <link name="front_right_upper_leg">
    <inertial>
      <origin xyz="0.005142373498529196 0.0024323677644133568 -0.12100915610790253" rpy="0.2643905306958363 -0.04853174688302708 -0.024046943559834943"/>
      <mass value="2.34"/>
      <inertia ixx="0.02755964678927691" ixy="0" ixz="0" iyy="0.02735491706466737" iyz="0" izz="0.0028481453594764797"/>
    </inertial>
    <collision>
      <origin xyz="0.0125 0 -0.16025" rpy="0 -0.077845 0"/>
      <geometry><cylinder radius="0.035" length="0.25147"/></geometry>
    </collision>
  </link>
  <joint name="front_right_hip_y" type="revolute">
    <origin xyz="0 -0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="front_right_hip"/>
    <child link="front_right_upper_leg"/>
    <limit lower="-0.89884456477707963539" upper="2.2951079663725435509" effort="45" velocity="17.647"/>
  </joint>
  <link name="front_right_lower_leg">
    <inertial>
      <origin xyz="0.00225794012658298 4.607596201822162e-05 -0.1800822913646698" rpy="-0.007266925694167092 -0.009591807116834161 0.00035255970529224356"/>
      <mass value="0.35"/>
      <inertia ixx="0.003999022654901177" ixy="0" ixz="0" iyy="0.0040503157598010785" iyz="0" izz="0.0001493402097647426"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.15025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.3005"/></geometry>
    </collision>
  </link>
  <joint name="front_right_knee" type="revolute">
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="front_right_upper_leg"/>
    <child link="front_right_lower_leg"/>
    <limit lower="-2.7929" upper="-0.247563" effort="115" velocity="12.0"/>
  </joint>
  <link name="front_right_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.036"/></geometry>
    </collision>
  </link>
  <joint name="front_right_foot_joint" type="fixed">
    <origin xyz="0 0 -0.3365" rpy="0 0 0"/>
    <parent link="front_right_lower_leg"/>
    <child link="front_right_foot"/>
  </joint>
  <link name="rear_left_hip">
    <inertial>
      <origin xyz="-0.005374345928430557 -0.012841847725212574 -9.875232353806496e-05" rpy="0.7165213493123055 -0.02956473059648479 0.03655230014702582"/>
      <mass value="1.68"/>
      <inertia ixx="0.0021147398873455382" ixy="0" ixz="0" iyy="0.0018129577956607131" iyz="0" izz="0.002265435737304666"/>
    </inertial>
  </link>
  <joint name="rear_left_hip_x" type="revolute">
    <origin xyz="-0.29785 0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="body"/>
    <child link="rear_left_hip"/>
    <limit lower="-0.78539816339744827899" upper="0.78539816339744827899" effort="45" velocity="17.647"/>
  </joint>
  <link name="rear_left_upper_leg">
    <inertial>
      <origin xyz="0.005142373498529196 -0.0024323679972440004 -0.12100915610790253" rpy="-0.26437828203369795 -0.04853174570753804 0.024046963096353124"/>
      <mass value="2.34"/>
      <inertia ixx="0.02755964961185679" ixy="0" ixz="0" iyy="0.027354914287651046" iyz="0" izz="0.002848145546743553"/>
    </inertial>
    <collision>
      <origin xyz="0.0125 0 -0.16025" rpy="0 -0.077845 0"/>
      <geometry><cylinder radius="0.035" length="0.25147"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_hip_y" type="revolute">
    <origin xyz="0 0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="rear_left_hip"/>
    <child link="rear_left_upper_leg"/>
    <limit lower="-0.89884456477707963539" upper="2.2951079663725435509" effort="45" velocity="17.647"/>
  </joint>
  <link name="rear_left_lower_leg">
    <inertial>
      <origin xyz="0.00225794012658298 4.607596201822162e-05 -0.1800822913646698" rpy="-0.007266925694167092 -0.009591807116834161 0.00035255970529224356"/>
      <mass value="0.35"/>
      <inertia ixx="0.003999022654901177" ixy="0" ixz="0" iyy="0.0040503157598010785" iyz="0" izz="0.0001493402097647426"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.15025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.3005"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_knee" type="revolute">
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="rear_left_upper_leg"/>
    <child link="rear_left_lower_leg"/>
    <limit lower="-2.7929" upper="-0.267153" effort="115" velocity="12.0"/>
  </joint>
  <link name="rear_left_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.036"/></geometry>
    </collision>
  </link>
  <joint name="rear_left_foot_joint" type="fixed">
    <origin xyz="0 0 -0.3365" rpy="0 0 0"/>
    <parent link="rear_left_lower_leg"/>
    <child link="rear_left_foot"/>
  </joint>
  <link name="rear_right_hip">
    <inertial>
      <origin xyz="-0.005374345928430557 -0.012841847725212574 -9.875232353806496e-05" rpy="0.7165213493123055 -0.02956473059648479 0.03655230014702582"/>
      <mass value="1.68"/>
      <inertia ixx="0.0021147398873455382" ixy="0" ixz="0" iyy="0.0018129577956607131" iyz="0" izz="0.002265435737304666"/>
    </inertial>
  </link>
  <joint name="rear_right_hip_x" type="revolute">
    <origin xyz="-0.29785 -0.055 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <parent link="body"/>
    <child link="rear_right_hip"/>
    <limit lower="-0.78539816339744827899" upper="0.78539816339744827899" effort="45" velocity="17.647"/>
  </joint>
  <link name="rear_right_upper_leg">
    <inertial>
      <origin xyz="0.005142373498529196 0.0024323677644133568 -0.12100915610790253" rpy="0.2643905306958363 -0.04853174688302708 -0.024046943559834943"/>
      <mass value="2.34"/>
      <inertia ixx="0.02755964678927691" ixy="0" ixz="0" iyy="0.02735491706466737" iyz="0" izz="0.0028481453594764797"/>
    </inertial>
    <collision>
      <origin xyz="0.0125 0 -0.16025" rpy="0 -0.077845 0"/>
      <geometry><cylinder radius="0.035" length="0.25147"/></geometry>
    </collision>
  </link>
  <joint name="rear_right_hip_y" type="revolute">
    <origin xyz="0 -0.110945 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="rear_right_hip"/>
    <child link="rear_right_upper_leg"/>
    <limit lower="-0.89884456477707963539" upper="2.2951079663725435509" effort="45" velocity="17.647"/>
  </joint>
  <link name="rear_right_lower_leg">
    <inertial>
      <origin xyz="0.00225794012658298 4.607596201822162e-05 -0.1800822913646698" rpy="-0.007266925694167092 -0.009591807116834161 0.00035255970529224356"/>
      <mass value="0.35"/>
      <inertia ixx="0.003999022654901177" ixy="0" ixz="0" iyy="0.0040503157598010785" iyz="0" izz="0.0001493402097647426"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.15025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.3005"/></geometry>
    </collision>
  </link>
  <joint name="rear_right_knee" type="revolute">
    <origin xyz="0.025 0 -0.3205" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <parent link="rear_right_upper_leg"/>
    <child link="rear_right_lower_leg"/>
    <limit lower="-2.7929" upper="-0.257725" effort="115" velocity="12.0"/>
  </joint>
  <link name="rear_right_foot">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.036"/></geometry>
    </collision>
  </link>
  <joint name="rear_right_foot_joint" type="fixed">
    <origin xyz="0 0 -0.3365" rpy="0 0 0"/>
    <parent link="rear_right_lower_leg"/>
    <child link="rear_right_foot"/>
  </joint>
</robot>
