<?xml version="1.0"?>
<!-- Every URDF joint type, unaligned and negative axes, a mimic joint listed
     before its master and one after, robot-level materials, every element. -->
<robot name="all_joint_types">
  <material name="blue"><color rgba="0 0 0.8 1"/></material>
  <material name="wood"><texture filename="textures/wood.png"/></material>
  <link name="world"/>
  <joint name="float" type="floating">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
  </joint>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.1" ixy="0.001" ixz="0.002" iyy="0.2" iyz="0.003" izz="0.3"/>
    </inertial>
    <visual name="body">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.4 0.3 0.1"/></geometry>
      <material name="blue"/>
    </visual>
    <collision name="body_collision">
      <geometry><box size="0.4 0.3 0.1"/></geometry>
    </collision>
  </link>
  <!-- A mimic joint before its master. -->
  <joint name="finger_b" type="prismatic">
    <parent link="hand"/>
    <child link="finger_b_link"/>
    <origin xyz="0 -0.02 0.05"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
    <mimic joint="finger_a" multiplier="1" offset="0"/>
  </joint>
  <link name="finger_b_link">
    <visual><geometry><mesh filename="meshes/finger.stl" scale="0.001 0.001 0.001"/></geometry></visual>
  </link>
  <joint name="slider" type="planar">
    <parent link="base"/>
    <child link="table"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="table">
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="red_inline"><color rgba="1 0 0 1"/></material>
    </visual>
  </link>
  <joint name="wheel" type="continuous">
    <parent link="base"/>
    <child link="wheel_link"/>
    <origin xyz="0.2 0.15 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 -1"/>
    <dynamics damping="0.1" friction="0.01"/>
  </joint>
  <link name="wheel_link">
    <visual><geometry><cylinder radius="0.05" length="0.02"/></geometry><material name="wood"/></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="table"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.05" rpy="0 0.3 0"/>
    <axis xyz="1 1 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
    <calibration rising="0.1" falling="-0.1"/>
    <safety_controller soft_lower_limit="-1.9" soft_upper_limit="1.9" k_position="10" k_velocity="5"/>
  </joint>
  <link name="upper_arm"/>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.3 0 0" rpy="0.5 -0.4 0.2"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.5" upper="0.5" effort="30" velocity="3"/>
  </joint>
  <link name="forearm"/>
  <joint name="extend" type="prismatic">
    <parent link="forearm"/>
    <child link="tool_base"/>
    <origin xyz="0.25 0 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-0.1" upper="0.2" effort="100" velocity="0.5"/>
  </joint>
  <link name="tool_base"/>
  <joint name="tool_mount" type="fixed">
    <parent link="tool_base"/>
    <child link="hand"/>
    <origin xyz="0 0 0.04" rpy="0 0 1.0"/>
  </joint>
  <link name="hand"/>
  <joint name="finger_a" type="prismatic">
    <parent link="hand"/>
    <child link="finger_a_link"/>
    <origin xyz="0 0.02 0.05"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>
  <link name="finger_a_link"/>
  <!-- A mimic joint after its master, with multiplier and offset. -->
  <joint name="wrist_follow" type="revolute">
    <parent link="hand"/>
    <child link="camera"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4" upper="4" effort="1" velocity="1"/>
    <mimic joint="elbow" multiplier="-0.5" offset="0.25"/>
  </joint>
  <link name="camera"/>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type></transmission>
  <gazebo reference="base"><material>Gazebo/Blue</material></gazebo>
</robot>
