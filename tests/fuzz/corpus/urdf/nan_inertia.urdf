<?xml version="1.0"?>
<!-- expect: inertial: -->
<robot name="panda">
  <!-- panda_link0 is the fixed base: Gaz et al. did not identify
       it (it does not move), so it has no inertial. -->
  <link name="panda_link0">
    <!-- capsule radius 0.06 length 0.03 -->
    <collision name="link0">
      <origin xyz="-0.075 0 0.06" rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link0.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="panda_link1">
    <!-- c_z is "don't care" in Gaz et al.; -0.04762 as in franka_ros -->
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="nan" iyz="0.019169" izz="0.009117"/>
    </inertial>
    <!-- capsule radius 0.06 length 0.283 -->
    <collision name="link1">
      <origin xyz="0 0 -0.1915" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link1.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
    <!-- capsule radius 0.06 length 0.12 -->
    <collision name="link2">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link2.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
    <!-- capsule radius 0.06 length 0.15 -->
    <collision name="link3">
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link3.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
    <!-- capsule radius 0.06 length 0.12 -->
    <collision name="link4">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link4.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
    <!-- capsule radius 0.06 length 0.1 -->
    <collision name="link5_a">
      <origin xyz="0 0 -0.26" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link5_a.obj"/></geometry>
    </collision>
    <!-- capsule radius 0.025 length 0.14 -->
    <collision name="link5_b">
      <origin xyz="0 0.08 -0.13" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link5_b.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
    <!-- capsule radius 0.05 length 0.08 -->
    <collision name="link6">
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link6.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
    <!-- capsule radius 0.04 length 0.14 -->
    <collision name="link7_a">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link7_a.obj"/></geometry>
    </collision>
    <!-- capsule radius 0.03 length 0.01 -->
    <!-- link7_b: the xacro's link7_sc frame, rpy (0 0 pi/4), is folded into this origin -->
    <collision name="link7_b">
      <origin xyz="0.04242640687119285 0.04242640687119285 0.082" rpy="0 1.5707963267948966 0.7853981633974483"/>
      <geometry><mesh filename="../../../../assets/panda/meshes/link7_b.obj"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <!-- panda_link8 is the flange frame (no inertial, no geometry). -->
  <link name="panda_link8"/>
</robot>
