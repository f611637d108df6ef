<robot name="malformed">
  <link name="a">
  <link name="b"/>
</robot>
