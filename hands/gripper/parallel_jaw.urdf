<?xml version="1.0"?>
<!-- A generic parallel-jaw gripper written for primgrasp (README.md beside this file):
     two prismatic fingers coupled by a <mimic>, 0 to 85 mm between the finger pads.
     Hand frame = palm frame: origin at the centre of the palm surface, +z the approach
     direction, the palm body at z < 0; the fingers close along y. -->
<robot name="parallel_jaw">
  <link name="gripper_palm_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="1.07e-4" ixy="0" ixz="0" iyy="1.07e-4" iyz="0" izz="1.6e-4"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.05 0.12 0.04"/></geometry>
    </collision>
  </link>
  <link name="gripper_left_finger_link">
    <!-- frame on the palm surface at the pad; the pad faces -y, the finger reaches 50 mm up -->
    <inertial>
      <origin xyz="0 0.005 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.1e-5" ixy="0" ixz="0" iyy="1.2e-5" iyz="0" izz="2.1e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 0.005 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <link name="gripper_right_finger_link">
    <!-- the mirror image of the left finger: the pad faces +y -->
    <inertial>
      <origin xyz="0 -0.005 0.025" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.1e-5" ixy="0" ixz="0" iyy="1.2e-5" iyz="0" izz="2.1e-6"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.005 0.025" rpy="0 0 0"/>
      <geometry><box size="0.02 0.01 0.05"/></geometry>
    </collision>
  </link>
  <joint name="gripper_left_finger_joint" type="prismatic">
    <!-- travel of the left pad from the middle, towards +y -->
    <parent link="gripper_palm_link"/>
    <child link="gripper_left_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.1"/>
  </joint>
  <joint name="gripper_right_finger_joint" type="prismatic">
    <parent link="gripper_palm_link"/>
    <child link="gripper_right_finger_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.0425" effort="40" velocity="0.1"/>
    <mimic joint="gripper_left_finger_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
