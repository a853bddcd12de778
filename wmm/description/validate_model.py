"""Physical checks of a loaded Pinocchio model: finite inertias, limits, a regular mass matrix.

Pinocchio loads a body without mass on a moving joint, or a point mass on a
revolute joint's axis, without complaint; its joint-space mass matrix is then
singular and ``aba`` returns NaN. :func:`validate_model` finds the joint that
moves nothing, by a Cholesky factorisation of the mass matrix (scaled to a unit
diagonal) at the neutral configuration and at a few seeded random ones.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from wmm.exceptions import ValidationError

if TYPE_CHECKING:
    import pinocchio

_ZERO_RTOL = 1e-12  # a diagonal entry of M below this times the largest one is zero
_PIVOT_TOL = 1e-10  # squared sine of the angle between a column of the scaled M and the earlier ones
_UNBOUNDED = math.pi  # sampling bound in place of an infinite position limit


def validate_model(model: pinocchio.Model, *, samples: int = 4, seed: int = 0) -> None:
    """Check a Pinocchio model for what makes its dynamics fail (NaN from ``aba``).

    The checks: every joint placement and body inertia is finite; masses are
    >= 0 and rotational inertias positive semi-definite; lower <= upper for
    every position limit where both are finite; and the joint-space mass
    matrix (``pinocchio.crba``) is positive definite at the neutral
    configuration and at ``samples`` random configurations within the limits
    (an infinite limit is replaced by +-pi), so that every moving subtree
    carries mass or inertia along its joint's motion.

    Args:
        model: the model, loaded from a URDF that :func:`validate_urdf_text` accepted.
        samples: the number of random configurations to test besides the neutral one.
        seed: the seed of the random configurations (numpy's generator; the
            global random state of Pinocchio is left alone).

    Raises:
        ValidationError: naming the joint at fault (``element``) and what would be valid.
    """
    import pinocchio

    _check_bodies(model)
    _check_limits(model)
    if model.nv == 0:
        return
    data = model.createData()
    rng = np.random.default_rng(seed)
    lower = np.where(np.isfinite(model.lowerPositionLimit), model.lowerPositionLimit, -_UNBOUNDED)
    upper = np.where(np.isfinite(model.upperPositionLimit), model.upperPositionLimit, _UNBOUNDED)
    configurations = [("the neutral configuration", pinocchio.neutral(model))]
    for _ in range(samples):
        q = pinocchio.normalize(model, rng.uniform(lower, upper))  # unit quaternions and complexes
        configurations.append((f"q = {np.array2string(q, precision=4, separator=', ')}", q))
    for where, q in configurations:
        mass_matrix = np.array(pinocchio.crba(model, data, q), dtype=float)
        upper_part = np.triu(mass_matrix)  # Pinocchio fills the upper triangle
        _check_mass_matrix(model, upper_part + np.triu(upper_part, 1).T, where)


def _check_bodies(model: pinocchio.Model) -> None:
    for joint in range(1, model.njoints):
        name = model.names[joint]
        placement = model.jointPlacements[joint]
        if not (np.all(np.isfinite(placement.translation)) and np.all(np.isfinite(placement.rotation))):
            raise ValidationError(
                f"joint {name!r} has a non-finite placement in its parent: expected finite numbers",
                element=name,
            )
        inertia = model.inertias[joint]
        mass = float(inertia.mass)
        lever, rotational = np.asarray(inertia.lever), np.asarray(inertia.inertia)
        if not (math.isfinite(mass) and np.all(np.isfinite(lever)) and np.all(np.isfinite(rotational))):
            raise ValidationError(
                f"the body moved by joint {name!r} has a non-finite inertia (mass {mass!r} kg, "
                f"centre of mass {lever.tolist()} m): expected finite masses, centres and inertias",
                element=name,
            )
        if mass < 0.0:
            raise ValidationError(
                f"the body moved by joint {name!r} has mass {mass!r} kg: expected a mass >= 0",
                element=name,
            )
        moments = np.linalg.eigvalsh(0.5 * (rotational + rotational.T))
        if moments[0] < -1e-12 * max(float(np.sum(np.abs(moments))), 1e-300):
            raise ValidationError(
                f"the body moved by joint {name!r} has principal moments of inertia "
                f"{moments.tolist()} kg m^2: expected all >= 0",
                element=name,
            )


def _check_limits(model: pinocchio.Model) -> None:
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    for joint in range(1, model.njoints):
        start = model.idx_qs[joint]
        for index in range(start, start + model.nqs[joint]):
            low, high = float(lower[index]), float(upper[index])
            if math.isfinite(low) and math.isfinite(high) and low > high:
                name = model.names[joint]
                raise ValidationError(
                    f"joint {name!r} has lower position limit {low!r} > upper {high!r} "
                    f"(configuration index {index}): expected lower <= upper",
                    element=name,
                )


def _check_mass_matrix(model: pinocchio.Model, mass_matrix: np.ndarray, where: str) -> None:
    """Raise naming the first velocity index where a Cholesky of the scaled matrix breaks down."""
    if not np.all(np.isfinite(mass_matrix)):
        raise ValidationError(f"the mass matrix at {where} is not finite", element=model.name)
    diagonal = np.diag(mass_matrix)
    largest = float(np.max(diagonal))
    for index, entry in enumerate(diagonal):
        if not entry > _ZERO_RTOL * largest:
            name, detail = _joint_of_velocity(model, index)
            raise ValidationError(
                f"joint {name!r}{detail} moves no mass and no inertia about its axis (at {where}): "
                "give its child link a mass and an inertia about the joint's axis, or make the "
                "joint fixed",
                element=name,
            )
    scale = 1.0 / np.sqrt(diagonal)
    scaled = mass_matrix * scale[:, None] * scale[None, :]
    factor = np.zeros_like(scaled)
    for k in range(scaled.shape[0]):
        pivot = scaled[k, k] - factor[k, :k] @ factor[k, :k]
        if not pivot > _PIVOT_TOL:
            name, detail = _joint_of_velocity(model, k)
            raise ValidationError(
                f"joint {name!r}{detail} moves no mass or inertia that the joints before it do not "
                f"already move (at {where}, its column of the mass matrix is a combination of "
                "theirs): give its "
                "child link a mass and an inertia about the joint's axis, or make the joint fixed",
                element=name,
            )
        factor[k, k] = math.sqrt(pivot)
        factor[k + 1 :, k] = (scaled[k + 1 :, k] - factor[k + 1 :, :k] @ factor[k, :k]) / factor[k, k]


def _joint_of_velocity(model: pinocchio.Model, index: int) -> tuple[str, str]:
    """The name of the joint that owns a velocity index, and which of its velocities it is."""
    for joint in range(1, model.njoints):
        start, count = model.idx_vs[joint], model.nvs[joint]
        if start <= index < start + count:
            return str(
                model.names[joint]
            ), "" if count == 1 else f" (its velocity {index - start} of {count})"
    return f"velocity {index}", ""
