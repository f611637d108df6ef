<robot name="duplicate_link">
  <link name="a"/>
  <link name="b"/>
  <link name="a"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
