# Default parameters of the wmm robot description.
#
# Every entry gives its value in SI units (lengths in m, angles in rad, masses
# in kg, rates in rad/s, torques in N m), the unit, and the source: "thesis"
# where the value comes from the thesis ("Motion Control of Welding Mobile
# Manipulator Traveling on Irregular Terrain", chapter or equation named), or
# "assumed" where the thesis is silent and wmm had to choose.
#
# The xacro file reads this file for its defaults; wmm reads it to check the
# names and values a user overrides (xacro itself ignores a mistyped name).
# "check" says what wmm accepts: positive, nonnegative, finite, half_angle (an angle
# in (-pi/2, pi/2) rad: a bare 45 would be radians, so degrees need the deg suffix),
# or a choice.
# Inertias are not listed: each follows from its link's mass and primitive
# shape (solid box, cylinder or cone of the sizes below).

# --- platform geometry -------------------------------------------------------
r:              {value: 0.025, unit: m, check: positive, source: "thesis ch. 4", doc: wheel radius}
b:              {value: 0.105, unit: m, check: positive, source: "thesis ch. 4", doc: half track, wheel to symmetry axis}
caster_offset:  {value: 0.20, unit: m, check: positive, source: assumed, doc: axle to caster contact, behind the axle}
wheel_width:    {value: 0.02, unit: m, check: positive, source: assumed, doc: wheel width (visual and inertia)}
deck_height:    {value: 0.04, unit: m, check: positive, source: assumed, doc: platform body height above the axle}

# --- arm geometry --------------------------------------------------------------
l1:             {value: 0.25, unit: m, check: positive, source: "thesis ch. 4", doc: mast, wheel contact line to joint2}
l2:             {value: 0.25, unit: m, check: positive, source: "thesis ch. 4", doc: link 2, joint2 to joint3}
l3:             {value: 0.25, unit: m, check: positive, source: "thesis ch. 4", doc: link 3, joint3 to joint4}
l4:             {value: 0.10, unit: m, check: positive, source: assumed (the thesis omits it), doc: link 4, joint4 to the lateral offset}
l5:             {value: 0.25, unit: m, check: positive, source: "thesis ch. 4", doc: lateral offset of the torch tip (moving-frame y)}
link_radius:    {value: 0.012, unit: m, check: positive, source: assumed, doc: radius of the arm's tubes (visual and inertia)}
torch_tilt:     {value: 0.7853981633974483, unit: rad, check: half_angle, source: "thesis 2.1 (45 deg)", doc: torch axis from straight down towards the wall}
torch_length:   {value: 0.08, unit: m, check: positive, source: assumed, doc: torch mount to tip, along the torch axis}
torch_side:     {value: right, unit: "", check: [right, left], source: "thesis 2.11 (P_my = -l5)", doc: side of the path the torch and the wall are on}

# --- joint limits --------------------------------------------------------------
joint2_lower:   {value: -1.9198621771937625, unit: rad, check: finite, source: assumed (-110 deg), doc: joint2 lower limit}
joint2_upper:   {value: 1.9198621771937625, unit: rad, check: finite, source: assumed (110 deg), doc: joint2 upper limit}
joint3_lower:   {value: 0.17453292519943295, unit: rad, check: finite, source: assumed (10 deg, clear of sin theta3 = 0), doc: joint3 lower limit}
joint3_upper:   {value: 2.9670597283903604, unit: rad, check: finite, source: assumed (170 deg), doc: joint3 upper limit}
joint4_lower:   {value: -1.9198621771937625, unit: rad, check: finite, source: assumed (-110 deg), doc: joint4 lower limit}
joint4_upper:   {value: 1.9198621771937625, unit: rad, check: finite, source: assumed (110 deg), doc: joint4 upper limit}
terrain_z_lower:     {value: -0.1, unit: m, check: finite, source: assumed, doc: lowest height of the platform centre C}
terrain_z_upper:     {value: 0.1, unit: m, check: finite, source: assumed, doc: highest height of the platform centre C}
terrain_pitch_lower: {value: -0.35, unit: rad, check: finite, source: assumed (about 20 deg), doc: largest nose-up pitch}
terrain_pitch_upper: {value: 0.35, unit: rad, check: finite, source: assumed (about 20 deg), doc: largest nose-down pitch}
# 274 rpm/V x 24 V = 6576 rpm at the motor shaft (thesis ch. 3); gearboxes assumed.
wheel_velocity_limit: {value: 22.954, unit: rad/s, check: positive, source: "thesis ch. 3 motor, assumed 1:30 gearbox", doc: wheel rate limit}
joint_velocity_limit: {value: 6.886, unit: rad/s, check: positive, source: "thesis ch. 3 motor, assumed 1:100 gearbox", doc: arm joint rate limit}
# 15 W motors (thesis ch. 3) at 6576 rpm give 0.0218 N m at the shaft; through the gearboxes.
wheel_effort_limit:   {value: 0.65, unit: N m, check: positive, source: "thesis ch. 3 motor, assumed 1:30 gearbox", doc: wheel torque limit}
joint_effort_limit:   {value: 2.18, unit: N m, check: positive, source: "thesis ch. 3 motor, assumed 1:100 gearbox", doc: arm joint torque limit}

# --- masses --------------------------------------------------------------------
platform_mass:  {value: 6.0, unit: kg, check: positive, source: assumed, doc: platform body with batteries and electronics (solid box)}
wheel_mass:     {value: 0.3, unit: kg, check: positive, source: assumed, doc: each driven wheel (solid cylinder)}
caster_mass:    {value: 0.1, unit: kg, check: positive, source: assumed, doc: passive caster (solid sphere)}
mast_mass:      {value: 0.5, unit: kg, check: positive, source: assumed, doc: mast, rigid with the platform (solid cylinder)}
link2_mass:     {value: 0.5, unit: kg, check: positive, source: assumed, doc: link 2 with the joint3 motor (solid cylinder)}
link3_mass:     {value: 0.5, unit: kg, check: positive, source: assumed, doc: link 3 with the joint4 motor (solid cylinder)}
link4_mass:     {value: 0.2, unit: kg, check: positive, source: assumed, doc: link 4 and the lateral bar (solid cylinder)}
torch_mass:     {value: 0.4, unit: kg, check: positive, source: assumed, doc: welding torch (solid cylinder; drawn as a tapered nozzle)}
