<robot name="unknown_mimic">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <mimic joint="jj" multiplier="2"/>
  </joint>
</robot>
