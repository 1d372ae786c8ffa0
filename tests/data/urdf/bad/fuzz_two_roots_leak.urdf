<?xml version="1.0"?>
<!-- expect: Two root links found -->
<!-- Found by make fuzz (fuzz_urdf, a mutation of tests/data/arm7.urdf): urdfdom leaks the links of a failed parse; LeakSanitizer reports are suppressed for liburdfdom_model (tests/lsan.supp). Meshes are not referenced. -->
<!--
  arm7: a TEST ROBOT, not a real product and not the Panda.  A 7-revolute-joint arm loosely
  modelled on a KUKA LBR iiwa 14 (shoulder height 0.36 m, upper arm 0.42 m, forearm 0.40 m,
  flange 0.126 m, alternating roll/pitch axes), made deliberately irregular so that code
  cannot lean on Panda link names, DH-shaped origins or symmetry:
  - links base, l1 ... l7, tool (a fixed flange carrying mass); joints a1 ... a7, tool_mount;
  - joint origins with non-zero rotations (rpy), joint axes along z, y and one slanted
    axis (0.6 0.8 0) at the wrist;
  - lateral offsets of 15 mm at the elbow, 10 mm at the wrist, 20 mm at the tool, so no two
    consecutive axes are guaranteed to intersect;
  - plausible masses (about 23 kg moving) and full, non-diagonal inertia tensors in rotated
    inertial frames (rpy != 0); every tensor is R diag(I1, I2, I3) R^T with I1..I3 positive
    and satisfying the triangle inequality;
  - limits on every joint; no collision or visual elements.
  Used by tests/crosscheck (independent KDL cross-check of `nsq inspect`).
-->
<robot name="arm7">
  <link name="base">
    <!-- a fixed base: its ma:s counts in total_mass but not in the dynamics -->
    <inertial>
      <origin xyz="-0.02 0.005 0.07" rpy="0.1 -0.05 0.2"/>
      <mass value="5.0"/>
      <inertia ixx="0.0625808" ixy="-0.0043464" ixz="-0.0008934" iyy="0.0634965" iyz="0.0105471" izz="0.0389227"/>
    </inertial>
  </link>

  <joint name="a1" type="revolute">
    <parent link="base"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="1.48" effort="320"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.0 -0.03 0.12" rpy="0.2 0.1 -0.3"/>
      <mass value="4.0"/>
      <inertia ixx="0.0332205" ixy="-0.0001126" ixz="0.0007750" iyy="0.0313719" iyz="0.0056545" izz="0.0140077"/>
    </inertial>
  </link>

  <joint name="a2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.2025" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094" upper="2.094" velocity="1.48" effort="320"/>
  </joint>
  <link name="l2">
    <inertial>
      <origin xyz="0.0003 0.059 0.042" rpy="-0.4 0.25 0.15"/>
      <mass value="4.0"/>
      <inertia ixx="0.0300025" ixy="-0.0009580" ixz="-0.0029137" iyy="0.0285005" iyz="-0.0056872" izz="0.0133970"/>
    </inertial>
  </link>

  <joint name="a3" type="revolute">
    <parent link="l2"/>
    <child link="l2"/>
    <origin xyz="0 0.2045 0" rpy="1.5707963267948966 0 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="1.75" effort="176"/>
  </joint>
  <link name="l3">
    <inertial>
      <origin xyz="1.004 0.03 0.13" rpy="0.3 -0.2 0.6"/>
      <mass value="3.0"/>
      <inertia ixx="0.0233337" ixy="0.0008420" ixz="-0.0049320" iyy="0.0231012" iyz="0.0032941" izz="0.0099651"/>
    </inertial>
  </link>

  <!-- elbow: axis along y of a frame that is only offset, 15 mm off the arm's centre line -->
  <joint name="a4" type="revolute">
    <parent link="l3"/>
    <child link="l4"/>
    <origin xyz="0.015 0 0.2155" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094" upper="2.094" velocity="1.31" effort="176"/>
  </joint>
  <link name="l4">
    <inertial>
      <origin xyz="-0.005 0.03 0.09" rpy="-0.15 0.35 0.05"/>
      <mass value="2.7"/>
      <inertia ixx="0.0160373" ixy="0.0005158" ixz="0.0030049" iyy="0.0163040" iyz="-0.0011242" izz="0.0070587"/>
    </inertial>
  </link>

  <joint name="a5" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="-0.015 0 0.1845" rpy="0 0 0.25"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967" upper="2.967" velocity="2.27" effort="110"/>
  </joint>
  <link name="l5">
    <inertial>
      <origin xyz="0.0001 0.021 0.076" rpy="0.05 -0.3 -0.25"/>
      <mass value="1.7"/>
      <inertia ixx="0.0098264" ixy="-0.0004934" ixz="0.0000606" iyy="0.0081867" iyz="0.0015773" izz="0.0051770"/>
    </inertial>
  </link>

  <!-- wrist pitch about a slanted axis, perpendicular to the forearm -->
  <joint name="a6" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0 0.01 0.2155" rpy="0.1 0 0"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-2.094" upper="2.094" velocity="2.36" effort="40"/>
  </joint>
  <link name="l6">
    <inertial>
      <origin xyz="0.002 -0.004 0.03" rpy="0.6 0.1 -0.2"/>
      <mass value="1.8"/>
      <inertia ixx="0.0046759" ixy="-0.0000502" ixz="-0.0004753" iyy="0.0046692" iyz="-0.0001967" izz="0.0038548"/>
    </inertial>
  </link>

  <joint name="a7" type="revolute">
    <parent link="l6"/>
    <child link="l7"/>
    <origin xyz="0 0 0.081" rpy="0 0 -0.3"/>
    <axis xyz="0 0 1"/>
    <limit lowerÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ="-3.054" upper="3.054" velocity="2.36" effort="40"/>
  </joint>
  <link name="l7">
    <inertial>
      <origin xyz="0 0.001 0.02" rpy="-0.2 0.4 0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.0011538" ixy="0.0000586" ixz="-0.0000865" iyy="0.0010120" iyz="0.0000015" izz="0.0009342"/>
    </inertial>
  </link>

  <!-- the flange: fixed, rotated and offset, and it carries mass (a tool plate) -->
  <joint name="tool_mount" type="fixed">
    <parent link="l7"/>
    <child link="tool"/>
    <origin xyz="0.02 0 0.045" rpy="0 0 0.7853981633974483"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.01 0 0.03" rpy="0.3 0.2 -0.1"/>
      <mass value="0.2"/>
      <inertia ixx="0.0003757" ixy="0.0000036" ixz="0.0000545" iyy="0.0002744" iyz="0.0000506" izz="0.0002498"/>
    </inertial>
  </link>
</robot>
