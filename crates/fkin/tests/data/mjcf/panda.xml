<!-- The Franka Emika Panda's kinematics (Franka's published modified-DH
     parameters) in MuJoCo's body layout: link frames equal the DH frames,
     the hand turned -45 degrees about its z. Written for fkin's tests and
     benchmarks; no geometry. -->
<mujoco model="panda">
  <compiler angle="radian" boundmass="0.01" boundinertia="0.001"/>
  <default>
    <default class="panda">
      <joint axis="0 0 1" range="-2.8973 2.8973"/>
      <default class="finger">
        <joint type="slide" axis="0 1 0" range="0 0.04"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="link0" childclass="panda">
      <body name="link1" pos="0 0 0.333">
        <joint name="joint1"/>
        <body name="link2" quat="1 -1 0 0">
          <joint name="joint2" range="-1.7628 1.7628"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
            <joint name="joint3"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
              <joint name="joint4" range="-3.0718 -0.0698"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <joint name="joint5"/>
                <body name="link6" quat="1 1 0 0">
                  <joint name="joint6" range="-0.0175 3.7525"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                    <joint name="joint7"/>
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                      <site name="tcp" pos="0 0 0.1034"/>
                      <body name="left_finger" pos="0 0 0.0584">
                        <joint name="finger_joint1" class="finger"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1">
                        <joint name="finger_joint2" class="finger"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <joint name="fingers" joint1="finger_joint1" joint2="finger_joint2" polycoef="0 1 0 0 0"/>
  </equality>
  <tendon>
    <fixed name="split">
      <joint joint="finger_joint1" coef="0.5"/>
      <joint joint="finger_joint2" coef="0.5"/>
    </fixed>
  </tendon>
</mujoco>
