<?xml version="1.0"?>
<!-- A 7-DOF Panda-like arm with a parallel gripper.
     Kinematics (joint origins, limits, velocity limits) follow the public Franka Emika
     Panda description (franka_description, panda_arm.xacro / hand.xacro).  Collision and
     visual geometry are coarse primitives authored for ltlmanip; see docs/robots.md.
     panda_tcp: the fingertip centre, 0.1034 m below the flange along the hand z axis,
     z pointing out of the gripper.  panda_finger_joint2 mimics panda_finger_joint1
     (opening per finger, 0 = closed, 0.04 = fully open). -->
<robot name="panda">

  <material name="white"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="dark"><color rgba="0.25 0.25 0.25 1"/></material>
  <material name="rail"><color rgba="0.45 0.45 0.5 1"/></material>
  <link name="panda_link0">
    <visual><origin xyz="0 0 0.075" rpy="0 0 0"/><geometry><cylinder radius="0.08" length="0.14"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.075" rpy="0 0 0"/><geometry><cylinder radius="0.08" length="0.14"/></geometry></collision>
    <visual><origin xyz="-0.06 0 0.05" rpy="0 0 0"/><geometry><box size="0.14 0.14 0.09"/></geometry><material name="white"/></visual>
    <collision><origin xyz="-0.06 0 0.05" rpy="0 0 0"/><geometry><box size="0.14 0.14 0.09"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <visual><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.18"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.18"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.068"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.068"/></geometry></collision>
  </link>
  <link name="panda_link2">
    <visual><origin xyz="0 -0.1 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.06" length="0.18"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 -0.1 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.06" length="0.18"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.062" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.062" length="0.12"/></geometry></collision>
  </link>
  <link name="panda_link3">
    <visual><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.13"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.07" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.13"/></geometry></collision>
    <visual><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry><sphere radius="0.062"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry><sphere radius="0.062"/></geometry></collision>
  </link>
  <link name="panda_link4">
    <visual><origin xyz="0 0.07 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0.07 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.055" length="0.12"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></collision>
  </link>
  <link name="panda_link5">
    <visual><origin xyz="0 0 -0.16" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.24"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 -0.16" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.24"/></geometry></collision>
  </link>
  <link name="panda_link6">
    <visual><origin xyz="0.044 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.09"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0.044 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.09"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.1"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.1"/></geometry></collision>
  </link>
  <link name="panda_link7">
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry><material name="white"/></visual>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.09"/></geometry></collision>
  </link>
  <link name="panda_link8">
  </link>
  <link name="panda_hand">
    <visual><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.06 0.2 0.055"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0 0.03" rpy="0 0 0"/><geometry><box size="0.06 0.2 0.055"/></geometry></collision>
  </link>
  <link name="panda_leftfinger">
    <visual><origin xyz="0 0.007 0.027" rpy="0 0 0"/><geometry><box size="0.02 0.014 0.054"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 0.007 0.027" rpy="0 0 0"/><geometry><box size="0.02 0.014 0.054"/></geometry></collision>
  </link>
  <link name="panda_rightfinger">
    <visual><origin xyz="0 -0.007 0.027" rpy="0 0 0"/><geometry><box size="0.02 0.014 0.054"/></geometry><material name="dark"/></visual>
    <collision><origin xyz="0 -0.007 0.027" rpy="0 0 0"/><geometry><box size="0.02 0.014 0.054"/></geometry></collision>
  </link>
  <link name="panda_tcp">
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.785398"/>
  </joint>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="20"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0.0" upper="0.04" velocity="0.2" effort="20"/>
    <mimic joint="panda_finger_joint1" multiplier="1" offset="0"/>
  </joint>
  <joint name="panda_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
</robot>
