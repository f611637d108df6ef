<!-- Every MJCF feature fkin reads, for its tests (compared with MuJoCo by
     scripts/mjcf_conformance): includes, nested default classes with
     class and childclass, frames, every orientation form, an extrinsic
     euler sequence, joint pos and ref, slides, balls, several joints in a
     body, a mocap body, unnamed bodies and sites, couplings, closures and
     tendons. -->
<mujoco model="features">
  <compiler angle="degree" eulerseq="XYZ" autolimits="true" boundmass="0.01" boundinertia="0.001"/>
  <include file="parts/defaults.xml"/>
  <worldbody>
    <site name="world_site" pos="0.1 0.2 0.3" euler="10 20 30"/>
    <body name="mocap_target" mocap="true" pos="1 0 0.5" quat="0 1 0 0"/>
    <body name="base" pos="0 0 0.5" axisangle="1 1 0 30">
      <joint name="slider" type="slide" axis="1 0 0" ref="0.1" range="-0.5 0.5"/>
      <frame pos="0.1 0 0" euler="0 0 90">
        <site name="in_frame" pos="0 0.1 0" zaxis="0 1 1"/>
        <body name="turret" pos="0 0 0.2">
          <joint name="yaw" axis="0 0 1" pos="0.05 0 0" ref="30" range="-170 170"/>
          <joint name="pitch" axis="0 1 0" pos="0 0 0.1"/>
          <include file="parts/arm.xml"/>
        </body>
      </frame>
      <body pos="0 0.3 0">
        <joint name="wrist" type="ball" pos="0 0 0.05"/>
        <site pos="0.1 0 0" xyaxes="0 1 0 -1 0 0"/>
        <body>
          <joint type="hinge" axis="1 1 1"/>
          <site/>
        </body>
      </body>
    </body>
    <body name="floater" pos="2 0 1" euler="30 0 45">
      <joint name="free" type="free"/>
      <body name="flap" pos="0.2 0 0" childclass="small">
        <joint name="flap_joint"/>
        <site name="flap_tip" class="tip"/>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="follow" joint1="elbow" joint2="yaw" polycoef="0.1 -0.5 0 0 0"/>
    <joint name="curved" joint1="flap_joint" joint2="pitch" polycoef="0 1 0.2 0 0"/>
    <connect name="loop" body1="forearm" body2="floater" anchor="0 0 0"/>
    <weld body1="mocap_target" body2="floater"/>
  </equality>
  <tendon>
    <fixed name="sum">
      <joint joint="yaw" coef="1"/>
      <joint joint="pitch" coef="-2"/>
    </fixed>
  </tendon>
</mujoco>
