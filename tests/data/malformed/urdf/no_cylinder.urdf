<?xml version="1.0"?>
<!-- The needle is a box: no radius to take. -->
<robot name="guide">
  <link name="patient"/>
  <link name="needle">
    <collision><origin xyz="0 0 -0.085"/><geometry><box size="0.00127 0.00127 0.17"/></geometry></collision>
  </link>
  <joint name="depth" type="prismatic">
    <parent link="patient"/>
    <child link="needle"/>
    <origin rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.17" effort="10" velocity="0.1"/>
  </joint>
</robot>
