<robot name="mimic_cycle">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><mimic joint="j2"/></joint>
  <joint name="j2" type="continuous">
    <parent link="b"/>
    <child link="c"/>
    <mimic joint="j1"/>
  </joint>
</robot>
