<robot name="two_parents">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j1" type="fixed"><parent link="a"/><child link="c"/></joint>
  <joint name="j2" type="fixed">
    <parent link="b"/>
    <child link="c"/>
  </joint>
</robot>
