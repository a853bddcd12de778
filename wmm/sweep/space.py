"""What a sweep runs: :class:`Sweep`, a grid or a seeded random sample over the parameters.

A sweep is a list of points over some swept parameters (the table's first
columns), plus fixed values for others; every other parameter keeps its default
(:data:`~wmm.sweep.parameters.PARAMETERS`). :meth:`Sweep.specs` gives one
:class:`~wmm.sweep.spec.RunSpec` per point, each with its own seed drawn from the
sweep's seed, so the same sweep always gives the same runs.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from wmm.exceptions import ParameterError, check_finite
from wmm.sweep.parameters import PARAMETERS, Value, check_name, full_values
from wmm.sweep.spec import RunSpec

Range = tuple[float, float] | Sequence[str]


@dataclass(frozen=True)
class Sweep:
    """Points over the swept parameters, and the fixed values of the others.

    Build one with :meth:`grid` or :meth:`sample`.

    Attributes:
        names: the swept parameters, in table order.
        points: one tuple of values (in ``names`` order) per run.
        fixed: (name, value) of parameters held at a value other than their default.
        seed: the sweep's seed; every run's seed is drawn from it.
    """

    names: tuple[str, ...]
    points: tuple[tuple[Value, ...], ...]
    fixed: tuple[tuple[str, Value], ...] = ()
    seed: int = 0

    def __post_init__(self) -> None:
        names = tuple(self.names)
        for name in names:
            check_name(name)
        if len(set(names)) != len(names):
            raise ParameterError("names", names, "each parameter swept once")
        fixed = tuple((str(n), v) for n, v in dict(self.fixed).items())
        clash = sorted(set(names) & {n for n, _ in fixed})
        if clash:
            raise ParameterError("fixed", clash, "parameters that are not also swept")
        points = tuple(tuple(point) for point in self.points)
        if not points:
            raise ParameterError("points", self.points, "at least one point")
        for point in points:
            if len(point) != len(names):
                raise ParameterError("points", point, f"{len(names)} values, one per swept parameter")
        checked = tuple(
            tuple(PARAMETERS[n].check(v) for n, v in zip(names, point, strict=True)) for point in points
        )
        full_values(dict(fixed))  # checks the fixed values
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "points", checked)
        object.__setattr__(self, "fixed", tuple((n, PARAMETERS[n].check(v)) for n, v in fixed))
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise ParameterError("seed", self.seed, "an integer >= 0")
        object.__setattr__(self, "seed", int(self.seed))

    @classmethod
    def grid(
        cls,
        axes: Mapping[str, Sequence[Value] | np.ndarray],
        *,
        fixed: Mapping[str, Value] | None = None,
        seed: int = 0,
    ) -> Sweep:
        """Every combination of the axes' values (the first axis varies slowest).

        Args:
            axes: parameter name -> its values, e.g. ``{"heading_offset": [0.0, 0.15, 0.3]}``.
            fixed: other parameters' values for every run.
            seed: the sweep's seed.

        Raises:
            ParameterError: an unknown name, an empty axis, or a bad value.
        """
        names = tuple(axes)
        if not names:
            raise ParameterError("axes", dict(axes), "at least one parameter and its values")
        columns = []
        for name in names:
            values = list(np.asarray(axes[name]).tolist()) if not isinstance(axes[name], str) else None
            if not values:
                raise ParameterError(name, axes[name], "a non-empty sequence of values")
            columns.append(values)
        return cls(names, tuple(itertools.product(*columns)), tuple((fixed or {}).items()), seed)

    @classmethod
    def sample(
        cls,
        ranges: Mapping[str, Range],
        n: int,
        *,
        seed: int = 0,
        fixed: Mapping[str, Value] | None = None,
    ) -> Sweep:
        """``n`` points drawn uniformly and independently, reproducibly from ``seed``.

        Args:
            ranges: parameter name -> ``(low, high)`` for a number (uniform in
                [low, high)) or a sequence of words for a categorical parameter.
            n: number of runs.
            seed: seeds the draw and every run's seed.
            fixed: other parameters' values for every run.

        Raises:
            ParameterError: an unknown name, a bad range, or ``n`` < 1.
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ParameterError("n", n, "an integer >= 1")
        names = tuple(ranges)
        if not names:
            raise ParameterError("ranges", dict(ranges), "at least one parameter and its range")
        rng = np.random.default_rng(np.random.SeedSequence(seed).spawn(2)[0])
        columns: list[list[Value]] = []
        for name in names:
            spec, item = ranges[name], check_name(name)
            if item.choices:
                words = [item.check(word) for word in spec]
                if not words:
                    raise ParameterError(name, spec, "a non-empty sequence of " + ", ".join(item.choices))
                columns.append([words[k] for k in rng.integers(0, len(words), size=int(n)).tolist()])
                continue
            try:
                low, high = (check_finite(name, bound) for bound in spec)
            except (TypeError, ValueError):
                raise ParameterError(name, spec, "(low, high) [" + item.unit + "]") from None
            if not low <= high:
                raise ParameterError(name, spec, "(low, high) with low <= high")
            columns.append(rng.uniform(low, high, size=int(n)).tolist())
        return cls(names, tuple(zip(*columns, strict=True)), tuple((fixed or {}).items()), seed)

    @property
    def size(self) -> int:
        """Number of runs."""
        return len(self.points)

    def specs(self) -> tuple[RunSpec, ...]:
        """One spec per point: every parameter's value, and the run's own seed."""
        children = np.random.SeedSequence(self.seed).spawn(2)[1].spawn(self.size)
        fixed = dict(self.fixed)
        out = []
        for index, (point, child) in enumerate(zip(self.points, children, strict=True)):
            values = full_values(fixed, dict(zip(self.names, point, strict=True)))
            seed = int(child.generate_state(1, dtype=np.uint32)[0])
            out.append(RunSpec(index, seed, tuple(values.items())))
        return tuple(out)
