<?xml version="1.0"?>
<!-- Links a and b are each other's parent: a loop that urdfdom takes (patient stays the only
     root). Reading the chain to the needle must stop at the loop, and the model must be freed. -->
<robot name="guide">
  <link name="patient"/>
  <link name="a"/>
  <link name="b"/>
  <link name="needle">
    <collision><origin xyz="0 0 -0.085"/><geometry><cylinder radius="0.000635" length="0.17"/></geometry></collision>
  </link>
  <joint name="a_to_needle" type="fixed"><parent link="a"/><child link="needle"/></joint>
  <joint name="b_to_a" type="prismatic">
    <parent link="b"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="a_to_b" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
