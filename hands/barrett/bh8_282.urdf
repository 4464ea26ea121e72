<?xml version="1.0"?>
<!-- Barrett BH8-282, written for primgrasp from the dimensions in design.md section 4
     (no third-party URDF or mesh used). Layout and conventions: README.md beside this file.
     Palm frame = hand frame: origin at the centre of the palm surface, +z the approach
     direction, the palm body at z < 0; finger 1 at x = +25 mm and finger 2 at x = -25 mm
     (the +y side), finger 3 (the thumb) on the -y side. Link frames of the fingers: x along
     the link (outward when open), inner/outer joint axes along -y, so a positive angle closes
     the finger towards +z and the palm axis. -->
<robot name="barrett_bh8_282">
  <link name="bh_palm_link">
    <!-- round palm, 89 mm across, 60 mm deep, its surface at z = 0 -->
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.000477" ixy="0" ixz="0" iyy="0.000477" iyz="0" izz="0.0005941"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0445" length="0.06"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_11_link">
    <!-- knuckle: frame on the spread axis, x towards the inner joint (A1 = 50 mm) -->
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="1.58e-05" ixy="0" ixz="0" iyy="7.768e-05" iyz="0" izz="7.646e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.077 0.025 0.027"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_12_link">
    <!-- inner link: inner axis at the origin, outer axis at x = A2 = 70 mm -->
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062"/>
      <inertia ixx="6.186e-06" ixy="0" ixz="0" iyy="4.601e-05" iyz="0" izz="4.764e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.092 0.0275 0.021"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_13_link">
    <!-- fingertip: outer axis at the origin, the tip at x = A3 = 50 mm -->
    <inertial>
      <origin xyz="0.01575 0 0" rpy="0 0 0"/>
      <mass value="0.042"/>
      <inertia ixx="3.322e-06" ixy="0" ixz="0" iyy="1.827e-05" iyz="0" izz="1.789e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01575 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0685 0.0205 0.023"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_21_link">
    <!-- knuckle: frame on the spread axis, x towards the inner joint (A1 = 50 mm) -->
    <inertial>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <mass value="0.14"/>
      <inertia ixx="1.58e-05" ixy="0" ixz="0" iyy="7.768e-05" iyz="0" izz="7.646e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.025 0 0" rpy="0 0 0"/>
      <geometry><box size="0.077 0.025 0.027"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_22_link">
    <!-- inner link: inner axis at the origin, outer axis at x = A2 = 70 mm -->
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062"/>
      <inertia ixx="6.186e-06" ixy="0" ixz="0" iyy="4.601e-05" iyz="0" izz="4.764e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.092 0.0275 0.021"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_23_link">
    <!-- fingertip: outer axis at the origin, the tip at x = A3 = 50 mm -->
    <inertial>
      <origin xyz="0.01575 0 0" rpy="0 0 0"/>
      <mass value="0.042"/>
      <inertia ixx="3.322e-06" ixy="0" ixz="0" iyy="1.827e-05" iyz="0" izz="1.789e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01575 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0685 0.0205 0.023"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_31_link">
    <!-- the stationary knuckle of the thumb, around its inner joint (its mass is in the palm) -->
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.025 0.027"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_32_link">
    <!-- inner link: inner axis at the origin, outer axis at x = A2 = 70 mm -->
    <inertial>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <mass value="0.062"/>
      <inertia ixx="6.186e-06" ixy="0" ixz="0" iyy="4.601e-05" iyz="0" izz="4.764e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.035 0 0" rpy="0 0 0"/>
      <geometry><box size="0.092 0.0275 0.021"/></geometry>
    </collision>
  </link>
  <link name="bh_finger_33_link">
    <!-- fingertip: outer axis at the origin, the tip at x = A3 = 50 mm -->
    <inertial>
      <origin xyz="0.01575 0 0" rpy="0 0 0"/>
      <mass value="0.042"/>
      <inertia ixx="3.322e-06" ixy="0" ixz="0" iyy="1.827e-05" iyz="0" izz="1.789e-05"/>
    </inertial>
    <collision>
      <origin xyz="0.01575 0 0" rpy="0 0 0"/>
      <geometry><box size="0.0685 0.0205 0.023"/></geometry>
    </collision>
  </link>
  <joint name="bh_j11_joint" type="revolute">
    <!-- spread of finger 1 (x = +25 mm): positive turns it from +y towards +x -->
    <parent link="bh_palm_link"/>
    <child link="bh_finger_11_link"/>
    <origin xyz="0.025 0 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.141592653589793" effort="2.0" velocity="1.0"/>
  </joint>
  <joint name="bh_j12_joint" type="revolute">
    <parent link="bh_finger_11_link"/>
    <child link="bh_finger_12_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.443460952792061" effort="2.0" velocity="1.0"/>
  </joint>
  <joint name="bh_j13_joint" type="revolute">
    <!-- outer = 42 deg + inner / 3 (the 1:3 coupling with its fixed offset) -->
    <parent link="bh_finger_12_link"/>
    <child link="bh_finger_13_link"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.7330382858376184" upper="1.5707963267948966" effort="1.0" velocity="1.0"/>
    <mimic joint="bh_j12_joint" multiplier="0.3333333333333333" offset="0.7330382858376184"/>
  </joint>
  <joint name="bh_j21_joint" type="revolute">
    <!-- spread of finger 2 (x = -25 mm): mirrors finger 1, from +y towards -x -->
    <parent link="bh_palm_link"/>
    <child link="bh_finger_21_link"/>
    <origin xyz="-0.025 0 0" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.141592653589793" upper="0" effort="2.0" velocity="1.0"/>
    <mimic joint="bh_j11_joint" multiplier="-1" offset="0"/>
  </joint>
  <joint name="bh_j22_joint" type="revolute">
    <parent link="bh_finger_21_link"/>
    <child link="bh_finger_22_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.443460952792061" effort="2.0" velocity="1.0"/>
  </joint>
  <joint name="bh_j23_joint" type="revolute">
    <!-- outer = 42 deg + inner / 3 (the 1:3 coupling with its fixed offset) -->
    <parent link="bh_finger_22_link"/>
    <child link="bh_finger_23_link"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.7330382858376184" upper="1.5707963267948966" effort="1.0" velocity="1.0"/>
    <mimic joint="bh_j22_joint" multiplier="0.3333333333333333" offset="0.7330382858376184"/>
  </joint>
  <joint name="bh_j31_joint" type="fixed">
    <!-- the thumb does not spread: its knuckle frame points along -y -->
    <parent link="bh_palm_link"/>
    <child link="bh_finger_31_link"/>
    <origin xyz="0 0 0" rpy="0 0 -1.5707963267948966"/>
  </joint>
  <joint name="bh_j32_joint" type="revolute">
    <parent link="bh_finger_31_link"/>
    <child link="bh_finger_32_link"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="2.443460952792061" effort="2.0" velocity="1.0"/>
  </joint>
  <joint name="bh_j33_joint" type="revolute">
    <!-- outer = 42 deg + inner / 3 (the 1:3 coupling with its fixed offset) -->
    <parent link="bh_finger_32_link"/>
    <child link="bh_finger_33_link"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.7330382858376184" upper="1.5707963267948966" effort="1.0" velocity="1.0"/>
    <mimic joint="bh_j32_joint" multiplier="0.3333333333333333" offset="0.7330382858376184"/>
  </joint>
</robot>
