<robot name="unknown_type">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="hinge">
    <parent link="a"/>
    <child link="b"/>
  </joint>
</robot>
