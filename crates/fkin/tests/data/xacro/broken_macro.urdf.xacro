<?xml version="1.0"?>
<robot name="broken" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="wheel" params="side">
    <link name="${side}_wheel" radius="${radius * 2}"/>
  </xacro:macro>
  <xacro:macro name="base" params="">
    <xacro:wheel side="left"/>
  </xacro:macro>
  <xacro:base/>
</robot>
