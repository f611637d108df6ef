<robot name="wide_tree">
  <link name="root"/>
  <link name="b0_l0"/>
  <joint name="b0_j0" type="revolute"><parent link="root"/><child link="b0_l0"/><origin xyz="0.1 0.0 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b0_l1"/>
  <joint name="b0_j1" type="revolute"><parent link="b0_l0"/><child link="b0_l1"/><origin xyz="0.1 0.0 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b0_l2"/>
  <joint name="b0_j2" type="revolute"><parent link="b0_l1"/><child link="b0_l2"/><origin xyz="0.1 0.0 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b0_l3"/>
  <joint name="b0_j3" type="revolute"><parent link="b0_l2"/><child link="b0_l3"/><origin xyz="0.1 0.0 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b1_l0"/>
  <joint name="b1_j0" type="revolute"><parent link="root"/><child link="b1_l0"/><origin xyz="0.1 0.01 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b1_l1"/>
  <joint name="b1_j1" type="revolute"><parent link="b1_l0"/><child link="b1_l1"/><origin xyz="0.1 0.01 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b1_l2"/>
  <joint name="b1_j2" type="revolute"><parent link="b1_l1"/><child link="b1_l2"/><origin xyz="0.1 0.01 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b1_l3"/>
  <joint name="b1_j3" type="revolute"><parent link="b1_l2"/><child link="b1_l3"/><origin xyz="0.1 0.01 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b2_l0"/>
  <joint name="b2_j0" type="revolute"><parent link="root"/><child link="b2_l0"/><origin xyz="0.1 0.02 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b2_l1"/>
  <joint name="b2_j1" type="revolute"><parent link="b2_l0"/><child link="b2_l1"/><origin xyz="0.1 0.02 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b2_l2"/>
  <joint name="b2_j2" type="revolute"><parent link="b2_l1"/><child link="b2_l2"/><origin xyz="0.1 0.02 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b2_l3"/>
  <joint name="b2_j3" type="revolute"><parent link="b2_l2"/><child link="b2_l3"/><origin xyz="0.1 0.02 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b3_l0"/>
  <joint name="b3_j0" type="revolute"><parent link="root"/><child link="b3_l0"/><origin xyz="0.1 0.03 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b3_l1"/>
  <joint name="b3_j1" type="revolute"><parent link="b3_l0"/><child link="b3_l1"/><origin xyz="0.1 0.03 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b3_l2"/>
  <joint name="b3_j2" type="revolute"><parent link="b3_l1"/><child link="b3_l2"/><origin xyz="0.1 0.03 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b3_l3"/>
  <joint name="b3_j3" type="revolute"><parent link="b3_l2"/><child link="b3_l3"/><origin xyz="0.1 0.03 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b4_l0"/>
  <joint name="b4_j0" type="revolute"><parent link="root"/><child link="b4_l0"/><origin xyz="0.1 0.04 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b4_l1"/>
  <joint name="b4_j1" type="revolute"><parent link="b4_l0"/><child link="b4_l1"/><origin xyz="0.1 0.04 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b4_l2"/>
  <joint name="b4_j2" type="revolute"><parent link="b4_l1"/><child link="b4_l2"/><origin xyz="0.1 0.04 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b4_l3"/>
  <joint name="b4_j3" type="revolute"><parent link="b4_l2"/><child link="b4_l3"/><origin xyz="0.1 0.04 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b5_l0"/>
  <joint name="b5_j0" type="revolute"><parent link="root"/><child link="b5_l0"/><origin xyz="0.1 0.05 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b5_l1"/>
  <joint name="b5_j1" type="revolute"><parent link="b5_l0"/><child link="b5_l1"/><origin xyz="0.1 0.05 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b5_l2"/>
  <joint name="b5_j2" type="revolute"><parent link="b5_l1"/><child link="b5_l2"/><origin xyz="0.1 0.05 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b5_l3"/>
  <joint name="b5_j3" type="revolute"><parent link="b5_l2"/><child link="b5_l3"/><origin xyz="0.1 0.05 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b6_l0"/>
  <joint name="b6_j0" type="revolute"><parent link="root"/><child link="b6_l0"/><origin xyz="0.1 0.06 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b6_l1"/>
  <joint name="b6_j1" type="revolute"><parent link="b6_l0"/><child link="b6_l1"/><origin xyz="0.1 0.06 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b6_l2"/>
  <joint name="b6_j2" type="revolute"><parent link="b6_l1"/><child link="b6_l2"/><origin xyz="0.1 0.06 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b6_l3"/>
  <joint name="b6_j3" type="revolute"><parent link="b6_l2"/><child link="b6_l3"/><origin xyz="0.1 0.06 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b7_l0"/>
  <joint name="b7_j0" type="revolute"><parent link="root"/><child link="b7_l0"/><origin xyz="0.1 0.07 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b7_l1"/>
  <joint name="b7_j1" type="revolute"><parent link="b7_l0"/><child link="b7_l1"/><origin xyz="0.1 0.07 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b7_l2"/>
  <joint name="b7_j2" type="revolute"><parent link="b7_l1"/><child link="b7_l2"/><origin xyz="0.1 0.07 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b7_l3"/>
  <joint name="b7_j3" type="revolute"><parent link="b7_l2"/><child link="b7_l3"/><origin xyz="0.1 0.07 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b8_l0"/>
  <joint name="b8_j0" type="revolute"><parent link="root"/><child link="b8_l0"/><origin xyz="0.1 0.08 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b8_l1"/>
  <joint name="b8_j1" type="revolute"><parent link="b8_l0"/><child link="b8_l1"/><origin xyz="0.1 0.08 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b8_l2"/>
  <joint name="b8_j2" type="revolute"><parent link="b8_l1"/><child link="b8_l2"/><origin xyz="0.1 0.08 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b8_l3"/>
  <joint name="b8_j3" type="revolute"><parent link="b8_l2"/><child link="b8_l3"/><origin xyz="0.1 0.08 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b9_l0"/>
  <joint name="b9_j0" type="revolute"><parent link="root"/><child link="b9_l0"/><origin xyz="0.1 0.09 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b9_l1"/>
  <joint name="b9_j1" type="revolute"><parent link="b9_l0"/><child link="b9_l1"/><origin xyz="0.1 0.09 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b9_l2"/>
  <joint name="b9_j2" type="revolute"><parent link="b9_l1"/><child link="b9_l2"/><origin xyz="0.1 0.09 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b9_l3"/>
  <joint name="b9_j3" type="revolute"><parent link="b9_l2"/><child link="b9_l3"/><origin xyz="0.1 0.09 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b10_l0"/>
  <joint name="b10_j0" type="revolute"><parent link="root"/><child link="b10_l0"/><origin xyz="0.1 0.1 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b10_l1"/>
  <joint name="b10_j1" type="revolute"><parent link="b10_l0"/><child link="b10_l1"/><origin xyz="0.1 0.1 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b10_l2"/>
  <joint name="b10_j2" type="revolute"><parent link="b10_l1"/><child link="b10_l2"/><origin xyz="0.1 0.1 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b10_l3"/>
  <joint name="b10_j3" type="revolute"><parent link="b10_l2"/><child link="b10_l3"/><origin xyz="0.1 0.1 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 -1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b11_l0"/>
  <joint name="b11_j0" type="revolute"><parent link="root"/><child link="b11_l0"/><origin xyz="0.1 0.11 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0.3 0.4 0.5"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b11_l1"/>
  <joint name="b11_j1" type="revolute"><parent link="b11_l0"/><child link="b11_l1"/><origin xyz="0.1 0.11 0.05" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b11_l2"/>
  <joint name="b11_j2" type="revolute"><parent link="b11_l1"/><child link="b11_l2"/><origin xyz="0.1 0.11 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="b11_l3"/>
  <joint name="b11_j3" type="revolute"><parent link="b11_l2"/><child link="b11_l3"/><origin xyz="0.1 0.11 0.05" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>
