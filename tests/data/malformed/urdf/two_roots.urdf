<?xml version="1.0"?>
<!-- The needle is attached to nothing: two root links. -->
<robot name="guide">
  <link name="patient"/>
  <link name="needle">
    <collision><origin xyz="0 0 -0.085"/><geometry><cylinder radius="0.000635" length="0.17"/></geometry></collision>
  </link>
</robot>
