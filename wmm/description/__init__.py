"""The robot description: parameters, xacro rendering, URDF export and validation."""

from wmm.description.parameters import Parameters, ParameterSpec, parameter_specs
from wmm.description.render import export_urdf, render_urdf

__all__ = ["ParameterSpec", "Parameters", "export_urdf", "parameter_specs", "render_urdf"]
