<?xml version="1.0"?>
<!--
  The welding mobile manipulator of the thesis "Motion Control of Welding Mobile
  Manipulator Traveling on Irregular Terrain", in wmm's conventions (z up, x
  forward, y left; every revolute joint of the chain turns about +y).

  Standalone: `xacro wmm.urdf.xacro [r:=0.03 ...]` needs no ROS; every include
  is relative. Defaults and their units and sources: ../config/defaults.yaml.
  xacro silently ignores a mistyped argument: wmm checks names and values.

  The floor appears as two virtual joints between the planar pose of the
  platform and its body: terrain_z (d0, the height of C) and terrain_pitch
  (theta1, a positive pitch puts the nose down). C, the origin of the moving
  frame, is the midpoint of the two wheels' ground contacts.
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="wmm">
  <xacro:property name="defaults" value="${xacro.load_yaml('../config/defaults.yaml')}"/>

  <!-- one argument per entry of defaults.yaml, same name -->
  <xacro:arg name="r" default="${defaults['r']['value']}"/>
  <xacro:arg name="b" default="${defaults['b']['value']}"/>
  <xacro:arg name="caster_offset" default="${defaults['caster_offset']['value']}"/>
  <xacro:arg name="wheel_width" default="${defaults['wheel_width']['value']}"/>
  <xacro:arg name="deck_height" default="${defaults['deck_height']['value']}"/>
  <xacro:arg name="l1" default="${defaults['l1']['value']}"/>
  <xacro:arg name="l2" default="${defaults['l2']['value']}"/>
  <xacro:arg name="l3" default="${defaults['l3']['value']}"/>
  <xacro:arg name="l4" default="${defaults['l4']['value']}"/>
  <xacro:arg name="l5" default="${defaults['l5']['value']}"/>
  <xacro:arg name="link_radius" default="${defaults['link_radius']['value']}"/>
  <xacro:arg name="torch_tilt" default="${defaults['torch_tilt']['value']}"/>
  <xacro:arg name="torch_length" default="${defaults['torch_length']['value']}"/>
  <xacro:arg name="torch_side" default="${defaults['torch_side']['value']}"/>
  <xacro:arg name="joint2_lower" default="${defaults['joint2_lower']['value']}"/>
  <xacro:arg name="joint2_upper" default="${defaults['joint2_upper']['value']}"/>
  <xacro:arg name="joint3_lower" default="${defaults['joint3_lower']['value']}"/>
  <xacro:arg name="joint3_upper" default="${defaults['joint3_upper']['value']}"/>
  <xacro:arg name="joint4_lower" default="${defaults['joint4_lower']['value']}"/>
  <xacro:arg name="joint4_upper" default="${defaults['joint4_upper']['value']}"/>
  <xacro:arg name="terrain_z_lower" default="${defaults['terrain_z_lower']['value']}"/>
  <xacro:arg name="terrain_z_upper" default="${defaults['terrain_z_upper']['value']}"/>
  <xacro:arg name="terrain_pitch_lower" default="${defaults['terrain_pitch_lower']['value']}"/>
  <xacro:arg name="terrain_pitch_upper" default="${defaults['terrain_pitch_upper']['value']}"/>
  <xacro:arg name="wheel_velocity_limit" default="${defaults['wheel_velocity_limit']['value']}"/>
  <xacro:arg name="joint_velocity_limit" default="${defaults['joint_velocity_limit']['value']}"/>
  <xacro:arg name="wheel_effort_limit" default="${defaults['wheel_effort_limit']['value']}"/>
  <xacro:arg name="joint_effort_limit" default="${defaults['joint_effort_limit']['value']}"/>
  <xacro:arg name="platform_mass" default="${defaults['platform_mass']['value']}"/>
  <xacro:arg name="wheel_mass" default="${defaults['wheel_mass']['value']}"/>
  <xacro:arg name="caster_mass" default="${defaults['caster_mass']['value']}"/>
  <xacro:arg name="mast_mass" default="${defaults['mast_mass']['value']}"/>
  <xacro:arg name="link2_mass" default="${defaults['link2_mass']['value']}"/>
  <xacro:arg name="link3_mass" default="${defaults['link3_mass']['value']}"/>
  <xacro:arg name="link4_mass" default="${defaults['link4_mass']['value']}"/>
  <xacro:arg name="torch_mass" default="${defaults['torch_mass']['value']}"/>
  <!-- thesis: the three-joint arm of arm.xacro; none: the platform alone, for mounting
       another arm (wmm.description.compose). Not a parameter of defaults.yaml. -->
  <xacro:arg name="arm" default="thesis"/>

  <xacro:include filename="macros.xacro"/>
  <xacro:include filename="platform.xacro"/>
  <xacro:if value="${'$(arg arm)' == 'thesis'}">
    <xacro:include filename="arm.xacro"/>
  </xacro:if>
</robot>
