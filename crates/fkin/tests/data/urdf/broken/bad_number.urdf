<robot name="bad_number">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0.1 oops 0.2 0.3"/>
  </joint>
</robot>
