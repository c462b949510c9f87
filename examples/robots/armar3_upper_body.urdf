<?xml version="1.0"?>
<!--
  ARMAR-III upper body for pileplan: holonomic platform (fixed here), hip (pitch, roll, yaw) and
  both 7-DOF arms up to the tool centre points, with collision shapes; no meshes, no inertias.

  Source of the numbers: the ARMAR-III description of the Simox toolbox (files ArmarIII.xml,
  ArmarIII-LeftArm.xml, ArmarIII-RightArm.xml, ArmarIII-LeftHand.xml, ArmarIII-RightHand.xml
  of Simox, VirtualRobot/data/robots/ArmarIII/; Simox is licensed under the GNU LGPL 2.1).
  Each joint below says which Simox node it transcribes. Conversion:
  - Simox lengths are mm and angles degrees; here metres and radians.
  - A Simox node's pose is parent * (its Transform entries in order) * rotation(axis, q), with
    DH = RotZ(theta) * TransZ(d) * TransX(a) * RotX(alpha). The product of a node's Transform
    entries is its URDF joint origin; its joint axis (default z) is the URDF axis.
  - Root frame base_link follows ROS REP 103: x forward, y left, z up, on the floor under the
    platform's centre (the origin of Simox "Platform"). Simox has x right, y forward, so the
    link "platform" keeps the Simox axes and is rotated by -90 deg about z.
  - Simox gives no joint efforts: effort="0" is a placeholder (this model is kinematics only);
    velocity is Simox's MaxVelocity, 1 rad/s.
  - The platform's own yaw joint (Simox "Yaw_Platform") and the head are left out.
  - Collision shapes (boxes, cylinders, spheres: urdfdom reads no capsules) cover the platform,
    torso, upper arms, elbows, forearms and hands. Simox's own collision models are Inventor
    meshes that are not part of the transcribed files; the lengths here follow the Simox
    kinematics (each shape says which), the radii and widths are pileplan's estimates of
    ARMAR-III's proportions, a little generous rather than tight. The head is left out.
  The zero pose has both arms reaching forward and down, hands pointing forward (+x); the
  left hand works at positive y, the right hand at negative y.
-->
<robot name="armar3_upper_body">
  <link name="base_link"/>
  <!-- Simox "Platform" (x right, y forward, z up) in the REP 103 root frame: RotZ(-90 deg). Simox Armar3_Base..Yaw_Platform DH chain at platform yaw 0 is the identity. -->
  <joint name="platform_joint" type="fixed">
    <parent link="base_link"/>
    <child link="platform"/>
    <origin xyz="0 0 0" rpy="0 0 -1.570796326794897"/>
  </joint>
  <link name="platform">
    <!-- holonomic platform: a round body up to 0.78 m, below the hip (Simox: hip pitch 890 mm above the platform origin, 158 mm ahead of it); radius 0.35 m estimated -->
    <collision>
      <origin xyz="0 0 0.39" rpy="0 0 0"/>
      <geometry><cylinder radius="0.35" length="0.78"/></geometry>
    </collision>
  </link>
  <!-- Simox "Hip Pitch": Translation(0, 158, 890) mm, axis x, limits -45..45 deg -->
  <joint name="hip_pitch" type="revolute">
    <parent link="platform"/>
    <child link="hip_pitch_link"/>
    <origin xyz="0 0.158 0.89" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="0" velocity="1"/>
  </joint>
  <link name="hip_pitch_link"/>
  <!-- Simox "Hip Roll": axis y, limits -45..45 deg -->
  <joint name="hip_roll" type="revolute">
    <parent link="hip_pitch_link"/>
    <child link="hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="0" velocity="1"/>
  </joint>
  <link name="hip_roll_link"/>
  <!-- Simox "Hip Yaw": axis z, limits -45..45 deg -->
  <joint name="hip_yaw" type="revolute">
    <parent link="hip_roll_link"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="0.7853981633974483" effort="0" velocity="1"/>
  </joint>
  <link name="torso">
    <!-- torso from just above the hip to above the shoulders (Simox: Center of Arms 485 mm above the hip yaw joint, 35 mm behind it; shoulders 232 mm to each side); width 0.30 m and depth 0.26 m estimated, narrower than the shoulders so that the arms hang clear -->
    <collision>
      <origin xyz="0 -0.035 0.30" rpy="0 0 0"/>
      <geometry><box size="0.30 0.26 0.50"/></geometry>
    </collision>
  </link>
  <!-- Simox "Center of Arms": Translation(0, -35, 485) mm -->
  <joint name="arms_center_joint" type="fixed">
    <parent link="torso"/>
    <child link="arms_center"/>
    <origin xyz="0 -0.035 0.485" rpy="0 0 0"/>
  </joint>
  <link name="arms_center"/>
  <!-- Simox "TrafoToLeftArm"/"TrafoToRightArm" Translation(-232, 0, 0) mm, then "Left Arm Base" DH(theta -90, alpha 90) -->
  <joint name="arm_base_l_joint" type="fixed">
    <parent link="arms_center"/>
    <child link="arm_base_l"/>
    <origin xyz="-0.232 0 0" rpy="1.570796326794897 0 -1.570796326794897"/>
  </joint>
  <link name="arm_base_l"/>
  <!-- Simox "Shoulder 1 L": DH(theta 90), axis z, limits -106.91..80 deg -->
  <joint name="shoulder_1_l" type="revolute">
    <parent link="arm_base_l"/>
    <child link="shoulder_1_l_link"/>
    <origin xyz="0 0 0" rpy="0 0 1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.865931503307138" upper="1.396263401595464" effort="0" velocity="1"/>
  </joint>
  <link name="shoulder_1_l_link"/>
  <!-- Simox "Shoulder 2 L": DH(alpha 90) DH(theta 75), axis z, limits -94.62..13.85 deg -->
  <joint name="shoulder_2_l" type="revolute">
    <parent link="shoulder_1_l_link"/>
    <child link="shoulder_2_l_link"/>
    <origin xyz="0 0 0" rpy="1.570796326794896 -1.308996938995747 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.651430538237035" upper="0.2417281014012146" effort="0" velocity="1"/>
  </joint>
  <link name="shoulder_2_l_link"/>
  <!-- Simox "Upperarm L": DH(alpha 90) DH(theta -90), axis z, limits -69.65..108.25 deg -->
  <joint name="upperarm_l" type="revolute">
    <parent link="shoulder_2_l_link"/>
    <child link="upperarm_l_link"/>
    <origin xyz="0 0 0" rpy="0 1.570796326794897 -1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.215621824014051" upper="1.889318915283862" effort="0" velocity="1"/>
  </joint>
  <link name="upperarm_l_link">
    <!-- upper arm: shoulder to elbow, 310 mm (Simox Elbow DH d), radius 0.055 m estimated; a sphere at the shoulder -->
    <collision>
      <origin xyz="0.01 0 -0.155" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <!-- Simox "Elbow L": DH(a 20, d -310, alpha 90) DH(theta 90), axis z, limits -122.96..55 deg -->
  <joint name="elbow_l" type="revolute">
    <parent link="upperarm_l_link"/>
    <child link="elbow_l_link"/>
    <origin xyz="0.02 0 -0.31" rpy="0 -1.570796326794897 1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.146056848252227" upper="0.9599310885968813" effort="0" velocity="1"/>
  </joint>
  <link name="elbow_l_link">
    <!-- elbow joint: a sphere, radius 0.055 m estimated -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <!-- Simox "Underarm L": DH(d -7.5, alpha -90) DH(theta 90), axis z, limits -108.25..69.65 deg -->
  <joint name="underarm_l" type="revolute">
    <parent link="elbow_l_link"/>
    <child link="underarm_l_link"/>
    <origin xyz="0 0 -0.0075" rpy="0 1.570796326794897 1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.889318915283862" upper="1.215621824014051" effort="0" velocity="1"/>
  </joint>
  <link name="underarm_l_link">
    <!-- forearm: elbow to wrist, 240 mm (Simox Wrist 1 DH d), radius 0.045 m estimated; it stops 40 mm short of the wrist so that the hand can bend to its limits -->
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
    </collision>
  </link>
  <!-- Simox "Wrist 1 L": DH(d -240, alpha -90) DH(theta -90), axis z, limits -29.36..24.11 deg -->
  <joint name="wrist_1_l" type="revolute">
    <parent link="underarm_l_link"/>
    <child link="wrist_1_l_link"/>
    <origin xyz="0 0 -0.24" rpy="0 -1.570796326794897 -1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5124286683855351" upper="0.4207988826558328" effort="0" velocity="1"/>
  </joint>
  <link name="wrist_1_l_link"/>
  <!-- Simox "Wrist 2 L": DH(alpha -90) DH(theta -90), axis z, limits -38.4..44.32 deg -->
  <joint name="wrist_2_l" type="revolute">
    <parent link="wrist_1_l_link"/>
    <child link="wrist_2_l_link"/>
    <origin xyz="0 0 0" rpy="0 -1.570796326794897 -1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6702064327658225" upper="0.7735299244838869" effort="0" velocity="1"/>
  </joint>
  <link name="wrist_2_l_link"/>
  <!-- Simox "EndArmL": DH(alpha 90); "Hand L Base" adds no transform -->
  <joint name="hand_l_base_joint" type="fixed">
    <parent link="wrist_2_l_link"/>
    <child link="hand_l_base"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
  </joint>
  <link name="hand_l_base">
    <!-- hand: wrist to the tool centre point, 130 mm (Simox TCP); palm 0.10 m wide and 0.05 m thick estimated, the palm's normal along -x (the approach axis of the IK config), its face through the TCP and the hand behind it (x from 0 to 0.05), so that a palm laid on a face at the TCP does not reach into what lies beside or below that face -->
    <collision>
      <origin xyz="0.025 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.05 0.10 0.11"/></geometry>
    </collision>
  </link>
  <!-- Simox "TCP L": Translation(0, 0, 130) mm along the hand base z axis -->
  <joint name="tcp_l_joint" type="fixed">
    <parent link="hand_l_base"/>
    <child link="tcp_l"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
  </joint>
  <link name="tcp_l"/>
  <!-- Simox "TrafoToLeftArm"/"TrafoToRightArm" Translation(232, 0, 0) mm, then "Right Arm Base" DH(theta -90, alpha 90) -->
  <joint name="arm_base_r_joint" type="fixed">
    <parent link="arms_center"/>
    <child link="arm_base_r"/>
    <origin xyz="0.232 0 0" rpy="1.570796326794897 0 -1.570796326794897"/>
  </joint>
  <link name="arm_base_r"/>
  <!-- Simox "Shoulder 1 R": DH(theta 90), axis z, limits -106.94..80 deg -->
  <joint name="shoulder_1_r" type="revolute">
    <parent link="arm_base_r"/>
    <child link="shoulder_1_r_link"/>
    <origin xyz="0 0 0" rpy="0 0 1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.866455102082736" upper="1.396263401595464" effort="0" velocity="1"/>
  </joint>
  <link name="shoulder_1_r_link"/>
  <!-- Simox "Shoulder 2 R": DH(alpha 90) DH(theta 105), axis z, limits -13.85..94.62 deg -->
  <joint name="shoulder_2_r" type="revolute">
    <parent link="shoulder_1_r_link"/>
    <child link="shoulder_2_r_link"/>
    <origin xyz="0 0 0" rpy="-1.570796326794896 -1.308996938995747 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2417281014012146" upper="1.651430538237035" effort="0" velocity="1"/>
  </joint>
  <link name="shoulder_2_r_link"/>
  <!-- Simox "Upperarm R": DH(alpha 90) DH(theta -90), axis z, limits -108.11..73.94 deg -->
  <joint name="upperarm_r" type="revolute">
    <parent link="shoulder_2_r_link"/>
    <child link="upperarm_r_link"/>
    <origin xyz="0 0 0" rpy="0 1.570796326794897 -1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.88687545433107" upper="1.290496448924607" effort="0" velocity="1"/>
  </joint>
  <link name="upperarm_r_link">
    <!-- upper arm: shoulder to elbow, 310 mm (Simox Elbow DH d), radius 0.055 m estimated; a sphere at the shoulder -->
    <collision>
      <origin xyz="0.01 0 -0.155" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <!-- Simox "Elbow R": DH(a 20, d -310, alpha 90) DH(theta 90), axis z, limits -114.58..55 deg -->
  <joint name="elbow_r" type="revolute">
    <parent link="upperarm_r_link"/>
    <child link="elbow_r_link"/>
    <origin xyz="0.02 0 -0.31" rpy="0 -1.570796326794897 1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.999798256935103" upper="0.9599310885968813" effort="0" velocity="1"/>
  </joint>
  <link name="elbow_r_link">
    <!-- elbow joint: a sphere, radius 0.055 m estimated -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <!-- Simox "Underarm R": DH(d 7.5, alpha -90) DH(theta 90), axis z, limits -69.65..108.25 deg -->
  <joint name="underarm_r" type="revolute">
    <parent link="elbow_r_link"/>
    <child link="underarm_r_link"/>
    <origin xyz="0 0 0.0075" rpy="0 1.570796326794897 1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.215621824014051" upper="1.889318915283862" effort="0" velocity="1"/>
  </joint>
  <link name="underarm_r_link">
    <!-- forearm: elbow to wrist, 240 mm (Simox Wrist 1 DH d), radius 0.045 m estimated; it stops 40 mm short of the wrist so that the hand can bend to its limits -->
    <collision>
      <origin xyz="0 0 -0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.18"/></geometry>
    </collision>
  </link>
  <!-- Simox "Wrist 1 R": DH(d -240, alpha -90) DH(theta -90), axis z, limits -29.18..29.88 deg -->
  <joint name="wrist_1_r" type="revolute">
    <parent link="underarm_r_link"/>
    <child link="wrist_1_r_link"/>
    <origin xyz="0 0 -0.24" rpy="0 -1.570796326794897 -1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5092870757319453" upper="0.5215043804959056" effort="0" velocity="1"/>
  </joint>
  <link name="wrist_1_r_link"/>
  <!-- Simox "Wrist 2 R": DH(alpha -90) DH(theta -90), axis z, limits -30.9..50.87 deg -->
  <joint name="wrist_2_r" type="revolute">
    <parent link="wrist_1_r_link"/>
    <child link="wrist_2_r_link"/>
    <origin xyz="0 0 0" rpy="0 -1.570796326794897 -1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5393067388662478" upper="0.8878489904895154" effort="0" velocity="1"/>
  </joint>
  <link name="wrist_2_r_link"/>
  <!-- Simox "EndArmR": DH(alpha 90); "Hand R Base" adds no transform -->
  <joint name="hand_r_base_joint" type="fixed">
    <parent link="wrist_2_r_link"/>
    <child link="hand_r_base"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
  </joint>
  <link name="hand_r_base">
    <!-- hand: wrist to the tool centre point, 130 mm (Simox TCP); palm 0.10 m wide and 0.05 m thick estimated, the palm's normal along -x (the approach axis of the IK config), its face through the TCP and the hand behind it (x from 0 to 0.05), so that a palm laid on a face at the TCP does not reach into what lies beside or below that face -->
    <collision>
      <origin xyz="0.025 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.05 0.10 0.11"/></geometry>
    </collision>
  </link>
  <!-- Simox "TCP R": Translation(0, 0, 130) mm along the hand base z axis -->
  <joint name="tcp_r_joint" type="fixed">
    <parent link="hand_r_base"/>
    <child link="tcp_r"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
  </joint>
  <link name="tcp_r"/>
</robot>
