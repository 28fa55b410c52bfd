<?xml version="1.0"?>
<!-- An 18 G needle (radius 0.635 mm, 17 cm) on an insertion guide: the insertion settings of
     docs/architecture.md section 5 (the point on the skin, the direction as two angles, the
     depth) as the joint values of a serial chain, read by URDFNeedleGuide (components/controller/).
     Frames: `patient` is the world (the scene's frame: x, y across the patient, z up, out of the
     skin; the needle goes in along -z when every joint is 0).
       entry_x, entry_y, entry_z  prismatic, m: the entry point on the skin, along the patient's
                                  x, y and z (z: the skin's height there)
       azimuth                    revolute about the patient's z, rad: the heading of the tilt,
                                  from +x towards +y
       tilt                       revolute about -y of the azimuth frame, rad: the angle between
                                  the needle and the patient's -z; a positive tilt sends the tip
                                  towards the azimuth's heading
       depth                      prismatic along the needle, m: how far the tip is past the
                                  entry point (negative: before the skin)
     Insertion direction (base to tip): v = (sin t cos a, sin t sin a, -cos t), a = azimuth,
     t = tilt; tip = entry point + depth v; base = tip - 0.17 v.
     The `needle` link's frame is at the tip, its z axis along v (a tool frame: z out of the
     tool); its cylinder (URDF cylinders lie along their own z) spans z from -0.17 (the base, the
     hub) to 0 (the tip). URDFNeedleGuide takes the needle's radius and length from the
     cylinder, and its axis from the cylinder's z, pointing from the base to the tip. -->
<robot name="needle_guide">
  <link name="patient"/>
  <link name="entry_x_carriage"/>
  <link name="entry_y_carriage"/>
  <link name="entry_point"/>
  <link name="azimuth_link"/>
  <link name="tilt_link"/>
  <link name="needle">
    <visual>
      <origin xyz="0 0 -0.085" rpy="0 0 0"/>
      <geometry><cylinder radius="0.000635" length="0.17"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 -0.085" rpy="0 0 0"/>
      <geometry><cylinder radius="0.000635" length="0.17"/></geometry>
    </collision>
  </link>

  <joint name="entry_x" type="prismatic">
    <parent link="patient"/>
    <child link="entry_x_carriage"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.25" upper="0.25" effort="10" velocity="0.1"/>
  </joint>
  <joint name="entry_y" type="prismatic">
    <parent link="entry_x_carriage"/>
    <child link="entry_y_carriage"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.25" upper="0.25" effort="10" velocity="0.1"/>
  </joint>
  <joint name="entry_z" type="prismatic">
    <parent link="entry_y_carriage"/>
    <child link="entry_point"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.25" upper="0.25" effort="10" velocity="0.1"/>
  </joint>
  <!-- all around -->
  <joint name="azimuth" type="revolute">
    <parent link="entry_point"/>
    <child link="azimuth_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="1" velocity="1"/>
  </joint>
  <!-- up to 80 degrees from the vertical, either way -->
  <joint name="tilt" type="revolute">
    <parent link="azimuth_link"/>
    <child link="tilt_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.3962634015954636" upper="1.3962634015954636" effort="1" velocity="1"/>
  </joint>
  <!-- the half turn about y makes the needle's z the insertion direction (-z of the patient at
       zero tilt); from 5 cm before the skin to the needle's whole length in -->
  <joint name="depth" type="prismatic">
    <parent link="tilt_link"/>
    <child link="needle"/>
    <origin xyz="0 0 0" rpy="0 3.141592653589793 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.17" effort="10" velocity="0.1"/>
  </joint>
</robot>
