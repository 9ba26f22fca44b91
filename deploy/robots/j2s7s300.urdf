<?xml version="1.0"?>
<!-- Kinova JACO2 7-DOF spherical wrist (j2s7s300), written for phri from the published joint
     origins, limits and masses (docs/reference.md). Primitive collision shapes: one
     cylinder along each link segment plus a sphere at each joint (a capsule). Inertias are those
     of a solid cylinder of the link's mass along its segment. q = Kinova's angle in rad, except
     joint 3 shifted by pi; all joints at pi is the upright "candle" pose. -->
<robot name="j2s7s300">
  <link name="j2s7s300_link_base">
    <inertial>
      <origin xyz="0 0 0.078375" rpy="-0 0 0"/>
      <mass value="0.468"/>
      <inertia ixx="0.00119518" ixy="0" ixz="0" iyy="0.00119518" iyz="0" izz="0.00047385"/>
    </inertial>
    <collision><origin xyz="0 0 0.078375" rpy="-0 0 0"/><geometry><cylinder radius="0.045" length="0.15675"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_1">
    <inertial>
      <origin xyz="0 0.0008 -0.059375" rpy="-0.01347286896 3.141592653589793 0"/>
      <mass value="0.748"/>
      <inertia ixx="0.00125783" ixy="0" ixz="0" iyy="0.00125783" iyz="0" izz="0.00075735"/>
    </inertial>
    <collision><origin xyz="0 0.0008 -0.059375" rpy="-0.01347286896 3.141592653589793 0"/><geometry><cylinder radius="0.045" length="0.118761"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_2">
    <inertial>
      <origin xyz="0 -0.1025 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0.845"/>
      <inertia ixx="0.00338704" ixy="0" ixz="0" iyy="0.00338704" iyz="0" izz="0.000855562"/>
    </inertial>
    <collision><origin xyz="0 -0.1025 0" rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.045" length="0.205"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.045"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_3">
    <inertial>
      <origin xyz="0 0 -0.1025" rpy="-0 3.141592653589793 0"/>
      <mass value="0.845"/>
      <inertia ixx="0.00329726" ixy="0" ixz="0" iyy="0.00329726" iyz="0" izz="0.000676"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1025" rpy="-0 3.141592653589793 0"/><geometry><cylinder radius="0.04" length="0.205"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_4">
    <inertial>
      <origin xyz="0 0.10365 -0.0057" rpy="-1.515858899 3.141592653589793 0"/>
      <mass value="0.676"/>
      <inertia ixx="0.00269855" ixy="0" ixz="0" iyy="0.00269855" iyz="0" izz="0.0005408"/>
    </inertial>
    <collision><origin xyz="0 0.10365 -0.0057" rpy="-1.515858899 3.141592653589793 0"/><geometry><cylinder radius="0.04" length="0.207613"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_5">
    <inertial>
      <origin xyz="0 0 -0.051875" rpy="-0 3.141592653589793 0"/>
      <mass value="0.463"/>
      <inertia ixx="0.000557107" ixy="0" ixz="0" iyy="0.000557107" iyz="0" izz="0.000283588"/>
    </inertial>
    <collision><origin xyz="0 0 -0.051875" rpy="-0 3.141592653589793 0"/><geometry><cylinder radius="0.035" length="0.10375"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.035"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_6">
    <inertial>
      <origin xyz="0 0.051875 0" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.463"/>
      <inertia ixx="0.000557107" ixy="0" ixz="0" iyy="0.000557107" iyz="0" izz="0.000283588"/>
    </inertial>
    <collision><origin xyz="0 0.051875 0" rpy="-1.5707963267948966 0 0"/><geometry><cylinder radius="0.035" length="0.10375"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.035"/></geometry></collision>
  </link>
  <link name="j2s7s300_link_7">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="-0 3.141592653589793 0"/>
      <mass value="0.99"/>
      <inertia ixx="0.002508" ixy="0" ixz="0" iyy="0.002508" iyz="0" izz="0.000792"/>
    </inertial>
    <collision><origin xyz="0 0 -0.08" rpy="-0 3.141592653589793 0"/><geometry><cylinder radius="0.04" length="0.16"/></geometry></collision>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="j2s7s300_end_effector"/>
  <joint name="j2s7s300_joint_1" type="continuous">
    <parent link="j2s7s300_link_base"/><child link="j2s7s300_link_1"/>
    <origin xyz="0 0 0.15675" rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.6283185307" effort="40"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2s7s300_joint_2" type="revolute">
    <parent link="j2s7s300_link_1"/><child link="j2s7s300_link_2"/>
    <origin xyz="0 0.0016 -0.11875" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.82" upper="5.463" velocity="0.6283185307" effort="80"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2s7s300_joint_3" type="continuous">
    <parent link="j2s7s300_link_2"/><child link="j2s7s300_link_3"/>
    <origin xyz="0 -0.205 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.6283185307" effort="40"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2s7s300_joint_4" type="revolute">
    <parent link="j2s7s300_link_3"/><child link="j2s7s300_link_4"/>
    <origin xyz="0 0 -0.205" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.524" upper="5.76" velocity="0.6283185307" effort="40"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2s7s300_joint_5" type="continuous">
    <parent link="j2s7s300_link_4"/><child link="j2s7s300_link_5"/>
    <origin xyz="0 0.2073 -0.0114" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.837758041" effort="20"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2s7s300_joint_6" type="revolute">
    <parent link="j2s7s300_link_5"/><child link="j2s7s300_link_6"/>
    <origin xyz="0 0 -0.10375" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="1.134" upper="5.149" velocity="0.837758041" effort="20"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2s7s300_joint_7" type="continuous">
    <parent link="j2s7s300_link_6"/><child link="j2s7s300_link_7"/>
    <origin xyz="0 0.10375 0" rpy="-1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.837758041" effort="20"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>
  <joint name="j2s7s300_joint_end_effector" type="fixed">
    <parent link="j2s7s300_link_7"/><child link="j2s7s300_end_effector"/>
    <origin xyz="0 0 -0.16" rpy="3.141592653589793 0 0"/>
  </joint>
</robot>
