<?xml version="1.0"?>
<!-- The depth joint's <limit> has no velocity: urdfdom rejects the file. -->
<robot name="guide">
  <link name="patient"/>
  <link name="needle">
    <collision><origin xyz="0 0 -0.085"/><geometry><cylinder radius="0.000635" length="0.17"/></geometry></collision>
  </link>
  <joint name="depth" type="prismatic">
    <parent link="patient"/>
    <child link="needle"/>
    <origin rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.17" effort="10"/>
  </joint>
</robot>
