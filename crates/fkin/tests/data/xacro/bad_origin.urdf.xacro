<?xml version="1.0"?>
<robot name="bad_origin" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="joint" params="name parent child offset">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="0 0 ${offset}"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/>
    </joint>
  </xacro:macro>
  <link name="a"/>
  <link name="b"/>
  <xacro:joint name="j" parent="a" child="b" offset="0.1m"/>
</robot>
