<?xml version="1.0"?>
<!--
  BopBop: the eight-joint biped of Pires and Lima's simulator (Vukobratovic's semi-inverse
  method): two legs with ankle, knee and hip pitch joints, a waist with a pitch and a roll
  joint, a trunk, no arms or head.

  bopbop-body: height=1 m mass=30 kg hip_width=0.1 H

  Scaled to a body of height H = 1 m and mass M = 30 kg (total of the links: 30 kg);
  hip joint spacing W = 0.1 H = 0.1 m.

  Generat lengths, z = -0.5 ankle height;
      malleolus to MT II head taken as 0.75 foot lengths; the sole is the foot's collision box,
      0.5 ankle height thick, its bottom face ankle height below the ankle;
    the waist link and the pen link are massless: they have no <inertial> (urdfdom accepts that);
    pen: a fixed frame at the top of the trunk (glenohumeral height) on its axis, the paper's
      pen at the top of the trunk;
    effort and velocity limits are nominal: 30 N m at 30 kg, scaled with M, and 10 rad/s.
-->
<robot name="bopbop">
  <!-- pelvis: Winter Table 4.1 'pelvis' (L4-L5 / greater trochanter): mass 0.142 M; COM 0.105 of the waist-to-hip-line length below the waist, on the z axis. Frame at the midpoint of the hip joints. Design choices: waist 0.05 H above the hip line (Winter gives no L4-L5 height); inertia of a solid box 0.1 H deep, W wide, 0.05 H tall taken about the COM (Winter gives no radius of gyration for the pelvis); visual: that box. -->
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.04475" rpy="0 0 0"/>
      <mass value="4.26"/>
      <inertia ixx="0.0044375" ixy="0" ixz="0" iyy="0.0044375" iyz="0" izz="0.0071"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.1 0.1 0.05"/></geometry>
    </visual>
  </link>
  <joint name="waist_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="waist"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 0"/>
    <limit lower="-0.9" upper="0.9" effort="30" velocity="10"/>
  </joint>
  <!-- waist: massless link between the two waist joints (no <inertial>; urdfdom accepts that) -->
  <link name="waist"/>
  <joint name="waist_roll" type="revolute">
    <parent lin¡="waist"/>
    <child link="trunk"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.9" upper="0.9" effort="30" velocity="10"/>
  </joint>
  <!-- trunk: Winter Table 4.1 'HAT (head arms trunk)' less 'pelvis': mass (0.678 - 0.142) M (BopBop has no arms or head; their mass is lumped in the trunk so that the body totals M). Frame at the waist joints; the trunk runs to the glenohumeral height, 0.288 H above the hip line (Fig. 4.1). COM placed so that pelvis + trunk have the HAT COM, 0.626 of that length above the hip line. Ixx = Iyy = m (0.496 L_HAT)^2, the HAT radius of gyration (approximation: the pelvis's share of it is ignored); Izz from a solid box 0.12 H x 0.18 H x trunk length (design choice); visual: that box. -->
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 0.166195455224" rpy="0 0 0"/>
      <mass value="16.08"/>
      <inertia ixx="0.328121261752" ixy="0" ixz="0" iyy="0.328121261752" iyz="0" izz="0.062712"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.119" rpy="0 0 0"/>
      <geometry><box size="0.12 0.18 0.238"/></geometry>
    </visual>
  </link>
  <joint name="pen_joint" type="fixed">
    <parent link="trunk"/>
    <child link="pen"/>
    <origin xyz="0 0 0.238" rpy="0 0 0"/>
  </joint>
  <!-- pen: massless frame at the top of the trunk (glenohumeral height) on its axis: the paper's pen at the top of the trunk -->
  <link name="pen"/>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="right_thigh"/>
    <origin xyz="0 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="30" velocity="10"/>
  </joint>
  <!-- right_thigh: Winter Table 4.1 'thigh' (greater trochanter / femoral condyles): mass 0.100 M, COM 0.433 L below the proximal joint, Ixx = Iyy = m (0.323 L)^2; L = 0.245 H (Fig. 4.1). Izz from a solid box 0.06 H x 0.06 H x L (design choice); visual: that box. -->
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.106085" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.018787044675" ixy="0" ixz="0" iyy="0.018787044675" iyz="0" izz="0.0018"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1225" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.245"/></geometry>
    </visual>
  </link>
  <joint name="right_knee_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.245" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="30" velocity="10"/>
  </joint>
  <!-- right_shank: Winter Table 4.1 'leg (shank)' (femoral condyles / medial malleolus): mass 0.0465 M, COM 0.433 L below the proximal joint, Ixx = Iyy = m (0.302 L)^2; L = 0.246 H (Fig. 4.1). Izz from a solid box 0.05 H x 0.05 H x L (design choice); visual: that box. -->
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.106518" rpy="0 0 0"/>
      <mass value="1.395"/>
      <inertia ixx="0.00769942526328" ixy="0" ixz="0" iyy="0.00769942526328" iyz="0" izz="0.00058125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.123" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.246"/></geometry>
    </visual>
  </link>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.246" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="30" velocity="10"/>
  </joint>
  <!-- right_foot: Winter Table 4.1 'foot' (lateral malleolus / head of metatarsal II): mass 0.0145 M; Fig. 4.1: length 0.152 H, breadth 0.055 H, ankle height 0.039 H. Frame at the ankle joint. Design choices: the ankle is 0.25 foot lengths ahead of the heel; Winter's COM is halfway between malleolus and MT II head; it is taken at the sole centre, x = 0.25 foot lengths, z = -0.5 ankle height (approximation: halfway along the malleolus to MT II line would be x = 0.375 foot lengths); Iyy = m (0.475 l)^2 with the malleolus to MT II length l taken as 0.75 foot lengths; Ixx, Izz from a solid box foot length x breadth x ankle height. Collision (the sole) and visual: a box foot length x breadth x 0.5 ankle height whose bottom face is the sole. -->
  <link name="right_foot">
    <inertial>
      <origin xyz="0.038 0 -0.0195" rpy="0 0 0"/>
      <mass value="0.435"/>
      <inertia ixx="0.0001647925" ixy="0" ixz="0" iyy="0.0012755167875" iyz="0" izz="0.00094717625"/>
    </inertial>
    <visual>
      <origin xyz="0.038 0 -0.02925" rpy="0 0 0"/>
      <geometry><box size="0.152 0.055 0.0195"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.038 0 -0.02925" rpy="0 0 0"/>
      <geometry><box size="0.152 0.055 0.0195"/></geometry>
    </collision>
  </link>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="left_thigh"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="30" velocity="10"/>
  </joint>
  <!-- left_thigh: Winter Table 4.1 'thigh' (greater trochanter / femoral condyles): mass 0.100 M, COM 0.433 L below the proximal joint, Ixx = Iyy = m (0.323 L)^2; L = 0.245 H (Fig. 4.1). Izz from a solid box 0.06 H x 0.06 H x L (design choice); visual: that box. -->
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.106085" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.018787044675" ixy="0" ixz="0" iyy="0.018787044675" iyz="0" izz="0.0018"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1225" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.245"/></geometry>
    </visual>
  </link>
  <joint name="left_knee_pitch" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.245" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="30" velocity="10"/>
  </joint>
  <!-- left_shank: Winter Table 4.1 'leg (shank)' (femoral condyles / medial malleolus): mass 0.0465 M, COM 0.433 L below the proximal joint, Ixx = Iyy = m (0.302 L)^2; L = 0.246 H (Fig. 4.1). Izz from a solid box 0.05 H x 0.05 H x L (design choice); visual: that box. -->
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.106518" rpy="0 0 0"/>
      <mass value="1.395"/>
      <inertia ixx="0.00769942526328" ixy="0" ixz="0" iyy="0.00769942526328" iyz="0" izz="0.00058125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.123" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.246"/></geometry>
    </visual>
  </link>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_shank"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.246" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="30" velocity="10"/>
  </joint>
  <!-- left_foot: Winter Table 4.1 'foot' (lateral malleolus / head of metatarsal II): mass 0.0145 M; Fig. 4.1: length 0.152 H, breadth 0.055 H, ankle height 0.039 H. Frame at the ankle joint. Design choices: the ankle is 0.25 foot lengths ahead of the heel; Winter's COM is halfway between malleolus and MT II head; it is taken at the sole centre, x = 0.25 foot lengths, z = -0.5 ankle height (approximation: halfway along the malleolus to MT II line would be x = 0.375 foot lengths); Iyy = m (0.475 l)^2 with the malleolus to MT II length l taken as 0.75 foot lengths; Ixx, Izz from a solid box foot length x breadth x ankle height. Collision (the sole) and visual: a box foot length x breadth x 0.5 ankle height whose bottom face is the sole. -->
  <link name="left_foot">
    <inertial>
      <origin xyz="0.038 0 -0.0195" rpy="0 0 0"/>
      <mass value="0.435"/>
      <inertia ixx="0.0001647925" ixy="0" ixz="0" iyy="0.0012755167875" iyz="0" izz="0.00094717625"/>
    </inertial>
    <visual>
      <origin xyz="0.038 0 -0.02925" rpy="0 0 0"/>
      <geometry><box size="0.152 0.055 0.0195"/></geometry>
    </visual>
    <collision>
      <origin xyz="0.038 0 -0.02925" rpy="0 0 0"/>
      <geometry><box size="0.152 0.055 0.0195"/></geometry>
    </collision>
  </link>
</robot>
