<?xml version="1.0"?>
<!-- Shared properties, materials and inertia macros of the wmm description. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- every argument as a number (or a word, for torch_side) -->
  <xacro:property name="r" value="${float('$(arg r)')}"/>
  <xacro:property name="b" value="${float('$(arg b)')}"/>
  <xacro:property name="c" value="${float('$(arg caster_offset)')}"/>
  <xacro:property name="wheel_width" value="${float('$(arg wheel_width)')}"/>
  <xacro:property name="deck_height" value="${float('$(arg deck_height)')}"/>
  <xacro:property name="l1" value="${float('$(arg l1)')}"/>
  <xacro:property name="l2" value="${float('$(arg l2)')}"/>
  <xacro:property name="l3" value="${float('$(arg l3)')}"/>
  <xacro:property name="l4" value="${float('$(arg l4)')}"/>
  <xacro:property name="l5" value="${float('$(arg l5)')}"/>
  <xacro:property name="link_radius" value="${float('$(arg link_radius)')}"/>
  <xacro:property name="torch_tilt" value="${float('$(arg torch_tilt)')}"/>
  <xacro:property name="torch_length" value="${float('$(arg torch_length)')}"/>
  <!-- sigma = +1 puts the torch on the left of the path (+y), -1 on the right -->
  <xacro:property name="sigma" value="${1.0 if '$(arg torch_side)' == 'left' else -1.0}"/>

  <material name="platform_orange"><color rgba="1.0 0.45 0.0 1.0"/></material>
  <material name="arm_blue"><color rgba="0.1 0.3 0.9 1.0"/></material>
  <material name="torch_red"><color rgba="0.85 0.1 0.1 1.0"/></material>
  <material name="rubber_grey"><color rgba="0.2 0.2 0.2 1.0"/></material>
  <material name="steel_grey"><color rgba="0.6 0.6 0.65 1.0"/></material>

  <!-- Solid box of mass m and sides x, y, z, centred at xyz. -->
  <xacro:macro name="box_inertial" params="m x y z xyz">
    <inertial>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <mass value="${m}"/>
      <inertia ixx="${m * (y*y + z*z) / 12.0}" ixy="0" ixz="0"
               iyy="${m * (x*x + z*z) / 12.0}" iyz="0" izz="${m * (x*x + y*y) / 12.0}"/>
    </inertial>
  </xacro:macro>

  <!-- Solid cylinder of mass m, radius a and length h along the local z, centred at xyz. -->
  <xacro:macro name="cylinder_z_inertial" params="m a h xyz">
    <inertial>
      <origin xyz="${xyz}" rpy="0 0 0"/>
      <mass value="${m}"/>
      <inertia ixx="${m * (3.0*a*a + h*h) / 12.0}" ixy="0" ixz="0"
               iyy="${m * (3.0*a*a + h*h) / 12.0}" iyz="0" izz="${m * a * a / 2.0}"/>
    </inertial>
  </xacro:macro>

  <!-- A link that only names a frame: no mass, no geometry. -->
  <xacro:macro name="virtual_link" params="name">
    <link name="${name}"/>
  </xacro:macro>
</robot>
