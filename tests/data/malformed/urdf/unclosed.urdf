<?xml version="1.0"?>
<!-- The needle's <link> is closed by </lnk>. -->
<robot name="guide">
  <link name="patient"/>
  <link name="needle">
    <collision><origin xyz="0 0 -0.085"/><geometry><cylinder radius="0.000635" length="0.17"/></geometry></collision>
  </lnk>
</robot>
