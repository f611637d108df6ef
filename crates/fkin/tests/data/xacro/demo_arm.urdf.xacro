<?xml version="1.0"?>
<!-- A two-link arm: a prefix argument, a macro from a package, lazy properties. -->
<robot name="demo_arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default=""/>
  <xacro:property name="prefix" value="$(arg prefix)"/>
  <xacro:property name="upper" value="${lower * 0.8}"/>
  <xacro:property name="lower" value="0.5"/>
  <xacro:include filename="$(find demo_arm_description)/urdf/link.xacro"/>

  <link name="${prefix}base_link"/>
  <xacro:arm_link prefix="${prefix}" name="upper_arm" parent="base_link" length="${upper}">
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </xacro:arm_link>
  <xacro:arm_link prefix="${prefix}" name="forearm" parent="upper_arm" axis="0 1 0">
    <origin xyz="0 0 ${upper}" rpy="${pi/2} 0 0"/>
  </xacro:arm_link>
</robot>
