<!-- A humanoid for fkin's tests and benchmarks: a free root, three-hinge
     hips and waist in one body each, ball shoulders, hinges elsewhere; 21
     bodies, 33 velocity dofs. Angles in degrees (MJCF's default). -->
<mujoco model="humanoid">
  <compiler eulerseq="zyx" boundmass="0.01" boundinertia="0.001"/>
  <default>
    <joint type="hinge" limited="true" range="-45 45"/>
    <default class="leg">
      <joint range="-60 30"/>
      <default class="knee">
        <joint axis="0 1 0" range="-160 2"/>
      </default>
    </default>
    <default class="arm">
      <site size="0.02" quat="0.7071068 0 0.7071068 0"/>
    </default>
  </default>
  <worldbody>
    <body name="pelvis" pos="0 0 1.0">
      <freejoint name="root"/>
      <site name="imu" pos="0 0 0.05"/>
      <body name="torso" pos="0 0 0.12">
        <joint name="waist_z" axis="0 0 1" pos="0 0 -0.05"/>
        <joint name="waist_y" axis="0 1 0" pos="0 0 -0.05"/>
        <joint name="waist_x" axis="1 0 0" pos="0 0 -0.05" range="-30 30"/>
        <body name="chest" pos="0 0 0.2" euler="0 5 0">
          <body name="neck" pos="0 0 0.22">
            <joint name="neck_y" axis="0 1 0"/>
            <body name="head" pos="0 0 0.1">
              <joint name="head_z" axis="0 0 1" ref="10"/>
              <site name="eyes" pos="0.09 0 0.05" zaxis="1 0 0"/>
            </body>
          </body>
          <body name="right_upper_arm" pos="0 -0.2 0.15" childclass="arm">
            <joint name="right_shoulder" type="ball" pos="0 0.02 0" limited="false"/>
            <body name="right_lower_arm" pos="0 0 -0.28" axisangle="0 1 0 -20">
              <joint name="right_elbow" axis="0 1 0" range="-150 0"/>
              <body name="right_hand" pos="0 0 -0.25">
                <joint name="right_wrist_x" axis="1 0 0"/>
                <joint name="right_wrist_y" axis="0 1 0"/>
                <site name="right_palm" pos="0 0 -0.08"/>
              </body>
            </body>
          </body>
          <body name="left_upper_arm" pos="0 0.2 0.15" childclass="arm">
            <joint name="left_shoulder" type="ball" pos="0 -0.02 0" limited="false"/>
            <body name="left_lower_arm" pos="0 0 -0.28" axisangle="0 1 0 -20">
              <joint name="left_elbow" axis="0 1 0" range="-150 0"/>
              <body name="left_hand" pos="0 0 -0.25">
                <joint name="left_wrist_x" axis="1 0 0"/>
                <joint name="left_wrist_y" axis="0 1 0"/>
                <site name="left_palm" pos="0 0 -0.08"/>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.1 -0.05" childclass="leg">
        <joint name="right_hip_x" axis="1 0 0"/>
        <joint name="right_hip_z" axis="0 0 1"/>
        <joint name="right_hip_y" axis="0 1 0" range="-120 20"/>
        <body name="right_shin" pos="0 0.01 -0.4" xyaxes="1 0 0 0 0.9950042 0.0998334">
          <joint name="right_knee" class="knee" pos="0 0 0.02"/>
          <body name="right_foot" pos="0 0 -0.4">
            <joint name="right_ankle_y" axis="0 1 0"/>
            <joint name="right_ankle_x" axis="1 0 0.5"/>
            <body name="right_toes" pos="0.15 0 -0.05">
              <joint name="right_toe" axis="0 1 0" range="-30 60"/>
              <site name="right_toe_tip" type="capsule" fromto="0.0 0 0 0.05 0 0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="left_thigh" pos="0 0.1 -0.05" childclass="leg">
        <joint name="left_hip_x" axis="1 0 0"/>
        <joint name="left_hip_z" axis="0 0 1"/>
        <joint name="left_hip_y" axis="0 1 0" range="-120 20"/>
        <body name="left_shin" pos="0 -0.01 -0.4" xyaxes="1 0 0 0 0.9950042 -0.0998334">
          <joint name="left_knee" class="knee" pos="0 0 0.02"/>
          <body name="left_foot" pos="0 0 -0.4">
            <joint name="left_ankle_y" axis="0 1 0"/>
            <joint name="left_ankle_x" axis="1 0 0.5"/>
            <body name="left_toes" pos="0.15 0 -0.05">
              <joint name="left_toe" axis="0 1 0" range="-30 60"/>
              <site name="left_toe_tip" type="capsule" fromto="0.0 0 0 0.05 0 0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
