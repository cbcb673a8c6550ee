<?xml version="1.0"?>
<!--
  The arm and hand of Bianco & Nolfi (2004), §3.1 and Figure 1.
  Units: metres, kilograms, radians. Every link frame has its origin at the joint that
  carries it and its long axis along local +Y, as in Figure 1 (centre); R_Joints turn
  about local Y, E_Joints bend about local Z (§3.1). Inertias are those of the solid
  shapes with the stated masses (box: m(b^2+c^2)/12; cylinder along Y: Iyy = m r^2/2,
  Ixx = Izz = m(3r^2 + L^2)/12). Effort 10 Nm (§3.1), velocity 500 deg/s = 8.7266 rad/s (§3.2).
  The base is placed by grasp.py at (0, 1.15, 0) m with local +Y along (0, -0.86, -0.5) (§3.1, SPEC A2).
-->
<robot name="bianco_nolfi_arm">
  <material name="grey"><color rgba="0.6 0.6 0.65 1"/></material>
  <material name="blue"><color rgba="0.25 0.4 0.8 1"/></material>
  <material name="orange"><color rgba="0.9 0.55 0.2 1"/></material>
  <material name="green"><color rgba="0.3 0.7 0.35 1"/></material>
  <!-- The fixed point the first segment is anchored to (§3.1); no mass, no shape. -->
  <link name="base"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <!-- R_Joint1: rotation of basic structure 1 about its long axis Y, range [-pi/2, pi/2] (§3.1) -->
  <joint name="R_Joint1" type="revolute"><parent link="base"/><child link="box1"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5707963" upper="1.5707963" effort="10" velocity="8.7266"/></joint>
  <!-- Basic structure 1 (shoulder), parallelepiped x=25 y=15 z=25 cm, 4.6 kg (§3.1, Figure 1 bottom-right) -->
  <link name="box1">
    <inertial><origin xyz="0 0.075 0"/><mass value="4.6"/>
      <inertia ixx="0.0325833" iyy="0.0479167" izz="0.0325833" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.075 0" rpy="0 0 0"/><geometry><box size="0.25 0.15 0.25"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0.075 0" rpy="0 0 0"/><geometry><box size="0.25 0.15 0.25"/></geometry></collision>
  </link>
  <!-- E_Joint1: elevation of the next segments, about local Z, range [0, pi/2]; 0 = straight (§3.1) -->
  <joint name="E_Joint1" type="revolute"><parent link="box1"/><child link="cylinder1"/>
    <origin xyz="0 0.15 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0000000" upper="1.5707963" effort="10" velocity="8.7266"/></joint>
  <!-- Basic structure 1, cylinder r=12.5 cm, length 50 cm, 12.3 kg: arm segment 1 (§3.1); has a contact sensor -->
  <link name="cylinder1">
    <inertial><origin xyz="0 0.25 0"/><mass value="12.3"/>
      <inertia ixx="0.3042969" iyy="0.0960938" izz="0.3042969" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.25 0" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.125" length="0.5"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0.25 0" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.125" length="0.5"/></geometry></collision>
  </link>
  <!-- R_Joint2: rotation of basic structure 2 about its long axis Y, range [-pi/2, pi/2] (§3.1) -->
  <joint name="R_Joint2" type="revolute"><parent link="cylinder1"/><child link="box2"/>
    <origin xyz="0 0.5 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5707963" upper="1.5707963" effort="10" velocity="8.7266"/></joint>
  <!-- Basic structure 2 (elbow), parallelepiped x=25 y=15 z=25 cm, 4.6 kg (§3.1, Figure 1 bottom-right) -->
  <link name="box2">
    <inertial><origin xyz="0 0.075 0"/><mass value="4.6"/>
      <inertia ixx="0.0325833" iyy="0.0479167" izz="0.0325833" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.075 0" rpy="0 0 0"/><geometry><box size="0.25 0.15 0.25"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0.075 0" rpy="0 0 0"/><geometry><box size="0.25 0.15 0.25"/></geometry></collision>
  </link>
  <!-- E_Joint2: elevation of the next segments, about local Z, range [0, pi/2]; 0 = straight (§3.1) -->
  <joint name="E_Joint2" type="revolute"><parent link="box2"/><child link="cylinder2"/>
    <origin xyz="0 0.15 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0000000" upper="1.5707963" effort="10" velocity="8.7266"/></joint>
  <!-- Basic structure 2, cylinder r=12.5 cm, length 50 cm, 12.3 kg: arm segment 2 (§3.1); has a contact sensor -->
  <link name="cylinder2">
    <inertial><origin xyz="0 0.25 0"/><mass value="12.3"/>
      <inertia ixx="0.3042969" iyy="0.0960938" izz="0.3042969" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.25 0" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.125" length="0.5"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0.25 0" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.125" length="0.5"/></geometry></collision>
  </link>
  <!-- R_Joint3: rotation of basic structure 3 about its long axis Y, range [0, pi] (§3.1) -->
  <joint name="R_Joint3" type="revolute"><parent link="cylinder2"/><child link="box3"/>
    <origin xyz="0 0.5 0"/><axis xyz="0 1 0"/>
    <limit lower="0.0000000" upper="3.1415927" effort="10" velocity="8.7266"/></joint>
  <!-- Basic structure 3 (wrist), parallelepiped x=25 y=15 z=25 cm, 4.6 kg (§3.1, Figure 1 bottom-right) -->
  <link name="box3">
    <inertial><origin xyz="0 0.075 0"/><mass value="4.6"/>
      <inertia ixx="0.0325833" iyy="0.0479167" izz="0.0325833" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.075 0" rpy="0 0 0"/><geometry><box size="0.25 0.15 0.25"/></geometry><material name="grey"/></visual>
    <collision><origin xyz="0 0.075 0" rpy="0 0 0"/><geometry><box size="0.25 0.15 0.25"/></geometry></collision>
  </link>
  <!-- E_Joint3: elevation of the next segments, about local Z, range [0, pi/2]; 0 = straight (§3.1) -->
  <joint name="E_Joint3" type="revolute"><parent link="box3"/><child link="palm"/>
    <origin xyz="0 0.15 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0000000" upper="1.5707963" effort="10" velocity="8.7266"/></joint>
  <!-- Basic structure 3, cylinder r=12.5 cm, length 10 cm, 2.5 kg: the palm, base of the hand (§3.1); has a contact sensor -->
  <link name="palm">
    <inertial><origin xyz="0 0.05 0"/><mass value="2.5"/>
      <inertia ixx="0.0118490" iyy="0.0195312" izz="0.0118490" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.05 0" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.125" length="0.1"/></geometry><material name="blue"/></visual>
    <collision><origin xyz="0 0.05 0" rpy="1.5707963 0 0"/><geometry><cylinder radius="0.125" length="0.1"/></geometry></collision>
  </link>
  <!-- O_Joint: opens (-) and closes (+) finger 1, range [-pi/10, pi/6] (§3.1). Finger 1 sits on the palm's +x rim. -->
  <joint name="O_Joint" type="revolute"><parent link="palm"/><child link="finger1"/>
    <origin xyz="0.1 0.1 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.3141593" upper="0.5235988" effort="10" velocity="8.7266"/></joint>
  <!-- Finger 1, first phalanx: parallelepiped x=5 y=20 z=20 cm, 1 kg (§3.1); contact sensor(s) -->
  <link name="finger1">
    <inertial><origin xyz="0 0.1 0"/><mass value="1.0"/>
      <inertia ixx="0.0066667" iyy="0.0035417" izz="0.0035417" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.1 0" rpy="0 0 0"/><geometry><box size="0.05 0.2 0.2"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0.1 0" rpy="0 0 0"/><geometry><box size="0.05 0.2 0.2"/></geometry></collision>
  </link>
  <!-- o_joint: closes (+) the upper part of finger 1, range [0, pi/2] (§3.1) -->
  <joint name="o_joint" type="revolute"><parent link="finger1"/><child link="phalanx"/>
    <origin xyz="0 0.2 0"/><axis xyz="0 0 1"/>
    <limit lower="0.0000000" upper="1.5707963" effort="10" velocity="8.7266"/></joint>
  <!-- Finger 1, additional phalanx: parallelepiped x=5 y=20 z=25 cm, 1.25 kg (§3.1); contact sensor(s) incl. the tip (§4.3) -->
  <link name="phalanx">
    <inertial><origin xyz="0 0.1 0"/><mass value="1.25"/>
      <inertia ixx="0.0106771" iyy="0.0067708" izz="0.0044271" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.1 0" rpy="0 0 0"/><geometry><box size="0.05 0.2 0.25"/></geometry><material name="orange"/></visual>
    <collision><origin xyz="0 0.1 0" rpy="0 0 0"/><geometry><box size="0.05 0.2 0.25"/></geometry></collision>
  </link>
  <!-- P_Joint: opens (-) and closes (+) finger 2, range [-pi/10, pi/4] (§3.1). Finger 2 sits on the palm's -x rim; its axis is -Z so that + closes. -->
  <joint name="P_Joint" type="revolute"><parent link="palm"/><child link="finger2"/>
    <origin xyz="-0.1 0.1 0"/><axis xyz="0 0 -1"/>
    <limit lower="-0.3141593" upper="0.7853982" effort="10" velocity="8.7266"/></joint>
  <!-- Finger 2: parallelepiped x=5 y=20 z=20 cm, 1 kg (§3.1); contact sensor(s) incl. the tip (§4.3) -->
  <link name="finger2">
    <inertial><origin xyz="0 0.1 0"/><mass value="1.0"/>
      <inertia ixx="0.0066667" iyy="0.0035417" izz="0.0035417" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0.1 0" rpy="0 0 0"/><geometry><box size="0.05 0.2 0.2"/></geometry><material name="green"/></visual>
    <collision><origin xyz="0 0.1 0" rpy="0 0 0"/><geometry><box size="0.05 0.2 0.2"/></geometry></collision>
  </link>
</robot>
