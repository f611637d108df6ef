<robot name="wrong_count">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.1 0.2" rpy="0 0 0"/>
  </joint>
</robot>
