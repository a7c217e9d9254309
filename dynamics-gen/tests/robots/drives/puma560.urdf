<?xml version="1.0" encoding="utf-8"?>
<!-- puma560: the PUMA 560 of dynamics/robots/puma560.toml (standard DH; Armstrong,
     Khatib & Burdick 1986 via Corke's Robotics Toolbox, with that file's two
     consistency changes) written as a URDF by detector/tests/data/logs/record_mujoco.py.
     Frames: puma560_link<i> is DH frame i-1 turned by q_i about its z axis (the frame
     at joint i's axis); joint i+1's origin is row i's constant part Tz(d) Tx(a) Rx(alpha)
     (xyz = a 0 d, rpy = alpha 0 0); each link's centre of mass and inertia tensor are
     moved from DH frame i into that frame (alpha a quarter turn: the tensor rotated
     exactly). puma560_tool is DH frame 6 (fixed, massless). Limits: the Toolbox's qlim
     (Wang & Chen 1991); no velocity or effort limits are published with this model.
     <dynamics>: link-side viscous B G^2 and Coulomb mean(|Tc+|, |Tc-|) |G| from the
     Toolbox's motor-side B, Tc and gear ratios G (the armature Jm G^2 is in
     puma560.toml, URDF has no key for it). -->
<robot name="puma560">
  <link name="puma560_base"/>
  <link name="puma560_link1">
    <inertial>
      <origin xyz="0 0 0.67183" rpy="0 0 0"/>
      <mass value="13.0"/>
      <inertia ixx="0.18" ixy="0" ixz="0" iyy="0.18" iyz="0" izz="0.35"/>
    </inertial>
  </link>
  <joint name="puma560_joint1" type="revolute">
    <parent link="puma560_base"/>
    <child link="puma560_link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927"/>
    <dynamics damping="5.802" friction="25.98"/>
  </joint>
  <link name="puma560_link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="puma560_joint2" type="revolute">
    <parent link="puma560_link1"/>
    <child link="puma560_link2"/>
    <origin xyz="0 0 0.67183" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414"/>
    <dynamics damping="9.497" friction="10.62"/>
  </joint>
  <link name="puma560_link3">
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.0698" ixy="0" ixz="0" iyy="0.0163" iyz="0" izz="0.086"/>
    </inertial>
  </link>
  <joint name="puma560_joint3" type="revolute">
    <parent link="puma560_link2"/>
    <child link="puma560_link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483"/>
    <dynamics damping="3.98" friction="6.364"/>
  </joint>
  <link name="puma560_link4">
    <inertial>
      <origin xyz="0 0 0.4508" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0013"/>
    </inertial>
  </link>
  <joint name="puma560_joint4" type="revolute">
    <parent link="puma560_link3"/>
    <child link="puma560_link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604"/>
    <dynamics damping="0.4116" friction="1.068"/>
  </joint>
  <link name="puma560_link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <joint name="puma560_joint5" type="revolute">
    <parent link="puma560_link4"/>
    <child link="puma560_link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295"/>
    <dynamics damping="0.4273" friction="0.8544"/>
  </joint>
  <link name="puma560_link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05"/>
    </inertial>
  </link>
  <joint name="puma560_joint6" type="revolute">
    <parent link="puma560_link5"/>
    <child link="puma560_link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916"/>
    <dynamics damping="0.2158" friction="0.5544"/>
  </joint>
  <link name="puma560_tool"/>
  <joint name="puma560_tool_joint" type="fixed">
    <parent link="puma560_link6"/>
    <child link="puma560_tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
