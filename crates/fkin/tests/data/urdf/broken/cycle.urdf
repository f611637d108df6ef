<robot name="cycle">
  <link name="root"/>
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ja" type="fixed"><parent link="c"/><child link="a"/></joint>
  <joint name="jb" type="fixed"><parent link="a"/><child link="b"/></joint>
  <joint name="jc" type="fixed"><parent link="b"/><child link="c"/></joint>
</robot>
