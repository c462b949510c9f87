<?xml version="1.0"?>
<!--
  ARMAR-III upper body for pileplan: holonomic platform (fixed here), hip (pitch, roll, yaw) and
  both 7-DOF arms up to the tool centre points. Kinematics only: no meshes, no inertias.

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
  <link name="platform"/>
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
  <link name="torso"/>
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
  <link name="upperarm_l_link"/>
  <!-- Simox "Elbow L": DH(a 20, d -310, alpha 90) DH(theta 90), axis z, limits -122.96..55 deg -->
  <joint name="elbow_l" type="revolute">
    <parent link="upperarm_l_link"/>
    <child link="elbow_l_link"/>
    <origin xyz="0.02 0 -0.31" rpy="0 -1.570796326794897 1.570796326794897"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.146056848252227" upper="0.9599310885968813" effort="0" velocity="1"/>
  </joint>
  <link name="elbow_l_link"/>
  <!-- Simox "Underarm L": DH(d -7.5, alpha -90) DH(theta 90), axis z, limits -108.25..69.65 deg -->
  <joint name="underarm_l" type="revolute">
    <parent link="elbow_l_link"/>
    <child link="underarm_l_link"/>
