<?xml version="1.0"?>
<!--
  gangway-sim scene: a motion-compensated offshore gangway on an ~80 m service
  operation vessel, and the wind-turbine tower with its landing platform.

  Contract (the book's model chapter, docs/src/model/overview.md):
  * root link `world` is the world frame {w}; with the vessel at rest it coincides
    with the base frame {0}: pedestal bottom centre, z up, boom along +x at slew = 0;
  * `slew` (about +z), `luff` (boom elevation, + raises the tip), `telescope`
    (extension from fully retracted along the boom), link `tip` at the bumper point;
  * inertials are the thesis values (Appendix B), about each centre of mass, with
    axes x along the boom, y along the luffing pin, z normal to both;
  * decorative links fixed to a moving link carry no mass.
  All angles are written to full double precision (pi/2 = 1.5707963267948966).
-->
<robot name="gangway_sov">
  <material name="hull_red"><color rgba="0.62 0.10 0.09 1"/></material>
  <material name="hull_dark"><color rgba="0.12 0.14 0.18 1"/></material>
  <material name="deck_grey"><color rgba="0.45 0.47 0.48 1"/></material>
  <material name="superstructure_white"><color rgba="0.92 0.93 0.94 1"/></material>
  <material name="gangway_yellow"><color rgba="0.96 0.72 0.08 1"/></material>
  <material name="gangway_white"><color rgba="0.88 0.89 0.90 1"/></material>
  <material name="steel"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="chrome"><color rgba="0.80 0.82 0.85 1"/></material>
  <material name="rubber"><color rgba="0.05 0.05 0.05 1"/></material>
  <material name="tower_white"><color rgba="0.85 0.86 0.86 1"/></material>
  <material name="tp_yellow"><color rgba="0.98 0.80 0.05 1"/></material>
  <material name="grating"><color rgba="0.35 0.37 0.36 1"/></material>

  <link name="world"/>

  <!-- Vessel: frame at the pedestal bottom centre (= {0}); deck at z = 0, still
       water line at z = -4.0 m (freeboard 4 m, draft 5 m). Its motion is prescribed
       by the vessel-motion model, so it carries no inertial. -->
  <joint name="vessel_motion" type="floating">
    <parent link="world"/>
    <child link="vessel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="vessel">
    <visual name="hull">
      <origin xyz="-39.2 0 -4.5" rpy="0 0 0"/>
      <geometry><box size="71.6 18.0 9.0"/></geometry>
      <material name="hull_red"/>
    </visual>
    <visual name="bow">
      <origin xyz="-3.4 0 -4.5" rpy="0 0 0.7853981633974483"/>
      <geometry><box size="9.0 9.0 9.0"/></geometry>
      <material name="hull_red"/>
    </visual>
    <visual name="boot_top">
      <origin xyz="-39.2 0 -3.7" rpy="0 0 0"/>
      <geometry><box size="71.7 18.1 0.6"/></geometry>
      <material name="hull_dark"/>
    </visual>
    <!-- the deck plate lies on the hull (its top 0.1 m above the hull's): coplanar
         top faces z-fight, and the colour seen would depend on float rounding -->
    <visual name="deck">
      <origin xyz="-39.2 0 0.05" rpy="0 0 0"/>
      <geometry><box size="71.6 17.8 0.1"/></geometry>
      <material name="deck_grey"/>
    </visual>
    <visual name="accommodation">
      <origin xyz="-22.0 0 5.0" rpy="0 0 0"/>
      <geometry><box size="22.0 16.0 10.0"/></geometry>
      <material name="superstructure_white"/>
    </visual>
    <visual name="bridge">
      <origin xyz="-16.0 0 11.5" rpy="0 0 0"/>
      <geometry><box size="8.0 17.0 3.0"/></geometry>
      <material name="superstructure_white"/>
    </visual>
    <visual name="funnel">
      <origin xyz="-40.0 0 4.0" rpy="0 0 0"/>
      <geometry><box size="6.0 4.0 8.0"/></geometry>
      <material name="hull_dark"/>
    </visual>
  </link>

  <joint name="pedestal_mount" type="fixed">
    <parent link="vessel"/>
    <child link="pedestal"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="pedestal">
    <visual name="base_ring">
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <geometry><cylinder radius="1.0" length="0.6"/></geometry>
      <material name="gangway_yellow"/>
    </visual>
  </link>

  <!-- Link 1, slewing king: D-H frame {1} has its z up; COM (0, 0, -1.07) in {1},
       i.e. 0.75 m above the pedestal bottom. -->
  <joint name="slew" type="continuous">
    <parent link="pedestal"/>
    <child link="king"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="1.0e6" velocity="0.5"/>
  </joint>
  <link name="king">
    <inertial>
      <origin xyz="0 0 0.75" rpy="0 0 0"/>
      <mass value="864.5"/>
      <inertia ixx="421" ixy="0" ixz="0" iyy="331" iyz="0" izz="524"/>
    </inertial>
    <visual name="column">
      <origin xyz="0 0 0.95" rpy="0 0 0"/>
      <geometry><cylinder radius="0.7" length="0.9"/></geometry>
      <material name="gangway_yellow"/>
    </visual>
    <visual name="head">
      <origin xyz="0.1 0 1.65" rpy="0 0 0"/>
      <geometry><box size="1.4 1.5 0.5"/></geometry>
      <material name="gangway_yellow"/>
    </visual>
  </link>
  <joint name="luff_cyl_base" type="fixed">
    <parent link="king"/>
    <child link="luff_cyl_base_mount"/>
    <!-- a1 = 1.2 m below and b1 = 0.8 m ahead of the luffing pin -->
    <origin xyz="0.8 0 0.62" rpy="0 0 0"/>
  </joint>
  <link name="luff_cyl_base_mount">
    <visual name="pin">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.9"/></geometry>
      <material name="steel"/>
    </visual>
  </link>

  <!-- Link 2, luffing boom: frame at the luffing pin, x along the boom, y along the
       pin, z normal. The axis is -y so that positive luff raises the tip. -->
  <joint name="luff" type="revolute">
    <parent link="king"/>
    <child link="luff_boom"/>
    <origin xyz="0 0 1.82" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.2617993877991494" upper="0.4363323129985824" effort="1.0e6" velocity="0.2"/>
  </joint>
  <link name="luff_boom">
    <inertial>
      <origin xyz="3.48 0 0" rpy="0 0 0"/>
      <mass value="532.2"/>
      <inertia ixx="212" ixy="0" ixz="0" iyy="1973" iyz="0" izz="2170"/>
    </inertial>
    <visual name="box_section">
      <origin xyz="3.55 0 0" rpy="0 0 0"/>
      <geometry><box size="7.9 1.1 0.9"/></geometry>
      <material name="gangway_white"/>
    </visual>
    <visual name="handrail_port">
      <origin xyz="3.55 0.52 0.95" rpy="0 0 0"/>
      <geometry><box size="7.9 0.06 0.06"/></geometry>
      <material name="gangway_yellow"/>
    </visual>
    <visual name="handrail_starboard">
      <origin xyz="3.55 -0.52 0.95" rpy="0 0 0"/>
      <geometry><box size="7.9 0.06 0.06"/></geometry>
      <material name="gangway_yellow"/>
    </visual>
  </link>
  <joint name="luff_cyl_rod" type="fixed">
    <parent link="luff_boom"/>
    <child link="luff_cyl_rod_mount"/>
    <!-- a2 = 2.75 m along the boom, b2 = 0.225 m below its axis -->
    <origin xyz="2.75 0 -0.225" rpy="0 0 0"/>
  </joint>
  <link name="luff_cyl_rod_mount">
    <visual name="pin">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.9"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <joint name="tele_cyl_base" type="fixed">
    <parent link="luff_boom"/>
    <child link="tele_cyl_base_mount"/>
    <origin xyz="0.2 0 -0.3" rpy="0 0 0"/>
  </joint>
  <link name="tele_cyl_base_mount"/>

  <!-- Link 3, telescopic boom: d3 = telescope + 2.15 m from the luffing pin;
       COM 2.90 m along the boom from its base. -->
  <joint name="telescope" type="prismatic">
    <parent link="luff_boom"/>
    <child link="tele_boom"/>
    <origin xyz="2.15 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="3.0" effort="1.0e6" velocity="0.5"/>
  </joint>
  <link name="tele_boom">
    <inertial>
      <origin xyz="2.90 0 0" rpy="0 0 0"/>
      <mass value="321.2"/>
      <inertia ixx="75" ixy="0" ixz="0" iyy="888" iyz="0" izz="958"/>
    </inertial>
    <visual name="box_section">
      <origin xyz="2.625 0 0.05" rpy="0 0 0"/>
      <geometry><box size="5.25 0.9 0.7"/></geometry>
      <material name="gangway_yellow"/>
    </visual>
    <visual name="walkway">
      <origin xyz="2.625 0 0.41" rpy="0 0 0"/>
      <geometry><box size="5.25 0.8 0.02"/></geometry>
      <material name="grating"/>
    </visual>
  </link>
  <joint name="tele_cyl_rod" type="fixed">
    <parent link="tele_boom"/>
    <child link="tele_cyl_rod_mount"/>
    <origin xyz="1.35 0 -0.3" rpy="0 0 0"/>
  </joint>
  <link name="tele_cyl_rod_mount"/>
  <joint name="tip_point" type="fixed">
    <parent link="tele_boom"/>
    <child link="tip"/>
    <origin xyz="5.65 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tip">
    <!-- the bumper's front surface is the tip point (the contact point) -->
    <visual name="bumper">
      <origin xyz="-0.2 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.2" length="1.0"/></geometry>
      <material name="rubber"/>
    </visual>
  </link>

  <!-- Turbine: monopile tower (6 m diameter) and landing platform, fixed in the
       world. Platform face (its bumper bar) at world x = 9.29 m. -->
  <joint name="tower_foundation" type="fixed">
    <parent link="world"/>
    <child link="tower"/>
    <origin xyz="16.29 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tower">
    <visual name="monopile">
      <origin xyz="0 0 -20.0" rpy="0 0 0"/>
      <geometry><cylinder radius="3.0" length="40.0"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="tower">
      <origin xyz="0 0 45.0" rpy="0 0 0"/>
      <geometry><cylinder radius="2.8" length="90.0"/></geometry>
      <material name="tower_white"/>
    </visual>
  </link>
  <joint name="platform_mount" type="fixed">
    <parent link="tower"/>
    <child link="platform"/>
    <origin xyz="-5.0 0 1.7" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual name="deck">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="4.0 8.0 0.4"/></geometry>
      <material name="grating"/>
    </visual>
    <visual name="bumper_bar">
      <origin xyz="-2.0 0 0.1" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.1" length="8.0"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="rail_port">
      <origin xyz="0 3.95 1.3" rpy="0 0 0"/>
      <geometry><box size="4.0 0.06 0.06"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="rail_starboard">
      <origin xyz="0 -3.95 1.3" rpy="0 0 0"/>
      <geometry><box size="4.0 0.06 0.06"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="post_port_outer">
      <origin xyz="-1.95 3.95 0.75" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 1.1"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="post_port_inner">
      <origin xyz="1.95 3.95 0.75" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 1.1"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="post_starboard_outer">
      <origin xyz="-1.95 -3.95 0.75" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 1.1"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="post_starboard_inner">
      <origin xyz="1.95 -3.95 0.75" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 1.1"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="gate_rail_port">
      <origin xyz="-1.95 2.4 1.3" rpy="0 0 0"/>
      <geometry><box size="0.06 3.1 0.06"/></geometry>
      <material name="tp_yellow"/>
    </visual>
    <visual name="gate_rail_starboard">
      <origin xyz="-1.95 -2.4 1.3" rpy="0 0 0"/>
      <geometry><box size="0.06 3.1 0.06"/></geometry>
      <material name="tp_yellow"/>
    </visual>
  </link>
  <!-- The contact face: its +x axis is the outward normal (towards the vessel). -->
  <joint name="platform_face_mount" type="fixed">
    <parent link="platform"/>
    <child link="platform_face"/>
    <origin xyz="-2.0 0 0.12" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="platform_face"/>
</robot>
