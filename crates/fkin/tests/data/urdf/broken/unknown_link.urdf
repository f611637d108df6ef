<robot name="unknown_link">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="bb"/>
  </joint>
</robot>
