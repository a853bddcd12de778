"""The floor of a sweep's run, from its parameters: a sine, an ISO 8608 floor, a step or a ramp.

The parameters (:data:`~wmm.sweep.parameters.PARAMETERS`) that shape it:

- ``terrain``: the kind, ``sine`` (the default; ``terrain_amplitude`` = 0 is flat
  ground, as before the other kinds existed), ``iso8608``, ``step`` or ``ramp``;
- ``sine``: ``terrain_amplitude`` [m] and ``terrain_period`` [m of travel], phase 0;
- ``iso8608``: ``terrain_class`` (A to H) and ``terrain_seed``, realised over
  :data:`ISO_LENGTH` of travel and repeated beyond it (a 600 s run at 0.1 m/s
  travels 60 m), so the floor under the caster behind the start exists;
- ``step``: ``terrain_height`` [m] (negative: down) centred at ``terrain_position``
  [m of travel], spread over :data:`STEP_WIDTH`;
- ``ramp``: a climb at ``terrain_angle`` [rad] from ``terrain_position`` over
  ``terrain_length`` [m of travel], each end blended over :data:`RAMP_BLEND`, level after.

Each kind is built through the terrain spec grammar (:func:`wmm.terrain.parse_terrain_spec`),
so :func:`floor_spec` is also what ``wmm simulate --terrain`` takes for the same floor.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from wmm.exceptions import ParameterError
from wmm.terrain.profile import TerrainProfile
from wmm.terrain.spec import parse_terrain_spec

#: The sweep parameters that shape the floor, in table order.
TERRAIN_NAMES = ("terrain", "terrain_amplitude", "terrain_period", "terrain_class", "terrain_seed",
                 "terrain_height", "terrain_position", "terrain_angle", "terrain_length")  # fmt: skip
#: The kinds of floor a sweep can ride.
FLOOR_KINDS = ("sine", "iso8608", "step", "ramp")
#: ISO 8608 classes (:data:`wmm.terrain.iso8608.ROAD_CLASSES`).
ISO_CLASSES = ("A", "B", "C", "D", "E", "F", "G", "H")
#: Length of an ISO 8608 realisation [m]; the floor repeats beyond it.
ISO_LENGTH = 30.0
#: Width over which a step changes level [m] (a 25 mm wheel on a few millimetres).
STEP_WIDTH = 0.03
#: Length of each blend of a ramp [m].
RAMP_BLEND = 0.1


def floor_spec(values: Mapping[str, object]) -> str:
    """The terrain spec (``wmm simulate --terrain`` grammar) of a set of sweep values; ``"flat"`` for none.

    Raises:
        ParameterError: an unknown kind.
    """
    kind = values.get("terrain", "sine")
    if kind == "sine":
        amplitude = float(values.get("terrain_amplitude", 0.0))  # type: ignore[arg-type]
        if amplitude <= 0.0:
            return "flat"
        return f"sine:amplitude={amplitude!r},period={float(values['terrain_period'])!r}"  # type: ignore[arg-type]
    if kind == "iso8608":
        seed = int(float(values["terrain_seed"]))  # type: ignore[arg-type]
        return f"iso8608:class={values['terrain_class']},seed={seed},length={ISO_LENGTH!r}"
    if kind == "step":
        height, at = float(values["terrain_height"]), float(values["terrain_position"])  # type: ignore[arg-type]
        return f"step:height={height!r},at={at!r},width={STEP_WIDTH!r}"
    if kind == "ramp":
        start = float(values["terrain_position"])  # type: ignore[arg-type]
        end = start + float(values["terrain_length"])  # type: ignore[arg-type]
        angle = float(values["terrain_angle"])  # type: ignore[arg-type]
        return f"ramp:angle={angle!r},start={start!r},end={end!r},blend={RAMP_BLEND!r}"
    raise ParameterError("terrain", kind, "one of " + ", ".join(FLOOR_KINDS))


def build_floor(values: Mapping[str, object]) -> TerrainProfile | None:
    """The floor of a set of sweep values (see the module's docstring); None for flat ground.

    Raises:
        ParameterError: a bad kind or a value the profile refuses.
    """
    spec = floor_spec(values)
    return None if spec == "flat" else parse_terrain_spec(spec)


def floor_label(values: Mapping[str, object]) -> str:
    """A short name of the floor for a person (mm, m, deg)."""
    kind = values.get("terrain", "sine")
    if kind == "iso8608":
        return f"ISO 8608 class {values['terrain_class']} (seed {int(float(values['terrain_seed']))})"  # type: ignore[arg-type]
    if kind == "step":
        return f"step {float(values['terrain_height']) * 1e3:g} mm"  # type: ignore[arg-type]
    if kind == "ramp":
        return f"ramp {math.degrees(float(values['terrain_angle'])):.3g} deg"  # type: ignore[arg-type]
    amplitude = float(values.get("terrain_amplitude", 0.0))  # type: ignore[arg-type]
    if amplitude <= 0.0:
        return "flat"
    return f"sine {float(values['terrain_period']):g} m, {amplitude * 1e3:g} mm"  # type: ignore[arg-type]
