<robot name="limit_order">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <limit lower="1.5" upper="-1.5" effort="1" velocity="1"/>
  </joint>
</robot>
