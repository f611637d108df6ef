<?xml version="1.0"?>
<!-- A link and the revolute joint that carries it. -->
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:macro name="arm_link" params="prefix name parent length:=0.5 axis:='0 0 1' *origin">
    <link name="${prefix}${name}">
      <visual>
        <geometry><cylinder radius="0.02" length="${length}"/></geometry>
      </visual>
    </link>
    <joint name="${prefix}${name}_joint" type="revolute">
      <parent link="${prefix}${parent}"/>
      <child link="${prefix}${name}"/>
      <xacro:insert_block name="origin"/>
      <axis xyz="${axis}"/>
      <limit lower="${-pi}" upper="${pi}" effort="10" velocity="${radians(180)}"/>
    </joint>
  </xacro:macro>
</robot>
