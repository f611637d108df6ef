<mujoco>
  <default>
    <joint axis="0 1 0"/>
    <site size="0.01"/>
    <default class="small">
      <joint axis="1 0 0" range="-10 10"/>
      <default class="tip">
        <site pos="0.05 0 0" quat="0 0 1 0"/>
      </default>
    </default>
  </default>
</mujoco>
