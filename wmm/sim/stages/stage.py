"""The kernel's pluggable parts: :class:`Stage` (sensing, estimation, metrics) and :class:`Actuation`.

Every control period the kernel (:mod:`wmm.sim.kernel`) calls, in a fixed order:

1. each stage's :meth:`Stage.sense` with the plant's :class:`~wmm.sim.truth.Truth`
   and the controller's :class:`~wmm.sim.belief.Belief`: a sensing stage reads
   from the truth only what its sensor could see and writes the belief fields it
   replaces; an estimator reads earlier stages' output from the belief;
2. the controller, on a state built from the belief alone;
3. the actuation's :meth:`Actuation.start` with the command, then
   :meth:`Actuation.advance` once per integration step;
4. the recorder, which appends the base columns and each stage's :meth:`Stage.row`
   (then the actuation's).

After the run (or its stop) each stage's :meth:`Stage.complete` may fill in the
rows of its own columns it left to then, :meth:`Stage.summarize` may add keys to the summary,
and :meth:`Stage.metadata` goes into the result's metadata under the stage's
name. A stage that raises a :class:`~wmm.exceptions.WmmError` (an unusable
estimate, a lost seam) stops the run with a
:class:`~wmm.exceptions.SimulationError` naming it.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping

import numpy as np

from wmm.control.controller import Command
from wmm.sim.belief import Belief
from wmm.sim.columns import Column
from wmm.sim.plant import Plant
from wmm.sim.truth import Truth


class Stage:
    """A step of the control period before the controller (see the module's docstring).

    Subclasses set :attr:`name` and :attr:`columns` and override what they need;
    the defaults do nothing.
    """

    #: Short name: the metadata key and the stop message's subject.
    name: str = "stage"
    #: The columns this stage adds to the record, in the order of :meth:`row`.
    columns: tuple[Column, ...] = ()

    def reset(self, truth: Truth, belief: Belief) -> None:  # noqa: B027 - optional hook
        """Start a run at ``truth`` (t = 0): clear memory, reseed sensors."""

    def sense(self, truth: Truth, belief: Belief) -> None:  # noqa: B027 - optional hook
        """Read what the sensor sees of ``truth`` and write the belief fields it replaces.

        Called at every control instant (``truth.sample`` True) and, in the
        continuous mode, at the Runge-Kutta stages between them (``truth.sample``
        False), where a sensor is not read again and the stage holds its output.
        """

    def row(self) -> tuple[float, ...]:
        """This sample's values of :attr:`columns` (``nan`` where there is none)."""
        return ()

    def metadata(self) -> Mapping[str, object]:
        """The stage's settings, JSON types only, for the result's metadata."""
        return {}

    def complete(self, columns: dict[str, np.ndarray]) -> None:  # noqa: B027 - optional hook
        """Fill in, after the run and before :meth:`summarize`, the rows :meth:`row` left ``nan``.

        For a metrics stage whose values nothing reads during the run (the weld's
        after arc on): its rows keep what they need, and it measures them all at
        once here, writing its own columns of ``columns`` (the record: float arrays,
        one row a sample) in place. It may be called more than once (a partial record
        on a stop, then the whole): it must not change the stage.
        """

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:  # noqa: B027
        """Add this stage's numbers to ``summary`` after the run (the record's ``columns`` given)."""


class Actuation(ABC):
    """How a command becomes motion: the plant stepped over one control period."""

    #: Short name, for the metadata.
    name: str = "actuation"
    #: The columns this actuation adds to the record, in the order of :meth:`row`.
    columns: tuple[Column, ...] = ()
    #: True when the applied command is the command itself (known before the period runs).
    ideal: bool = False

    def reset(self, truth: Truth) -> None:  # noqa: B027 - optional hook
        """Start a run at ``truth`` (the motors' angles at rest)."""

    @abstractmethod
    def start(self, command: Command, plant: Plant, *, final: bool = False) -> None:
        """Take the command to hold over the period that begins.

        ``final`` marks the run's last sample, which is recorded but not run: the
        motors' sensors are not sampled again.
        """

    @abstractmethod
    def advance(self, q: np.ndarray, s: float, h: float) -> tuple[np.ndarray, float]:
        """One integration step h [s] from (q, s): the new configuration and travel [m]."""

    def advance_period(self, q: np.ndarray, s: float, h: float, steps: int) -> tuple[np.ndarray, float]:
        """``steps`` integration steps of h [s]: the whole period (:meth:`advance` repeated)."""
        for _ in range(steps):
            q, s = self.advance(q, s, h)
        return q, s

    @abstractmethod
    def applied(self) -> Command:
        """The command as the motors applied it over the period (its mean rates), for the record."""

    def row(self) -> tuple[float, ...]:
        """This period's values of :attr:`columns`."""
        return ()

    def metadata(self) -> Mapping[str, object]:
        """The actuation's settings, JSON types only."""
        return {}

    def summarize(self, columns: Mapping[str, np.ndarray], summary: dict[str, object]) -> None:  # noqa: B027
        """Add this actuation's numbers to ``summary`` after the run."""
