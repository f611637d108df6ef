<mujoco>
  <body name="upper_arm" pos="0.3 0 0" quat="0.9659258 0 0.258819 0">
    <joint name="elbow" ref="-15" range="-120 120"/>
    <body name="forearm" pos="0.25 0 0" zaxis="0 -1 1">
      <joint name="forearm_roll" axis="0 0 1" limited="false" range="-1 1"/>
      <site name="grip" type="cylinder" fromto="0 0 0 0.2 0.1 0"/>
    </body>
  </body>
</mujoco>
