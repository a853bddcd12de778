"""Gear backlash: a dead band between the motor's side of a gearbox and its output.

The play operator (hysteresis): the output angle stays put while the drive angle
(the motor angle over the gear ratio) moves inside a band of total width ``width``
around it, and is pushed along at the band's edge. Kinematic, as the rest of the
plant: the output has no inertia of its own, so the flank in contact is the one the
drive last pushed. On reversal the output stands still while the drive crosses the
band: the lost motion that makes the thesis's experimental errors vibrate (4.2).
"""

from __future__ import annotations

from wmm.exceptions import check_nonnegative


class Backlash:
    """A play of total width ``width`` [rad at the output] (0: a rigid gearbox).

    Args:
        width: the dead band [rad], >= 0.
    """

    def __init__(self, width: float = 0.0) -> None:
        self.width = check_nonnegative("backlash width", width)
        self._half = 0.5 * self.width
        self.reset()

    def reset(self, output: float = 0.0, drive: float | None = None) -> None:
        """Start with the output at ``output`` [rad] and the drive at ``drive`` (centred if None)."""
        self.output = output
        self._drive = output if drive is None else drive
        self.output = min(max(self.output, self._drive - self._half), self._drive + self._half)

    def update(self, drive: float) -> float:
        """Move the drive side to ``drive`` [rad]; return the output angle [rad]."""
        half = self._half
        if drive - self.output > half:
            self.output = drive - half
        elif self.output - drive > half:
            self.output = drive + half
        self._drive = drive
        return self.output

    @property
    def drive(self) -> float:
        """The drive side's angle [rad] (motor angle over the gear ratio)."""
        return self._drive
