"""The heat input of a run as it goes, one sample at a time: :class:`RunningHeatInput`.

The weld stage needs each row's heat input while the arc is off (the ``settled``
rule reads it at the next instant) and then for the rows it measures after the run,
one after another: the power over the travel speed's moving mean over the procedure's
``heat_input_window``, the trapezoid rule from the first sample, as
:func:`wmm.weld.metrics.heat_input` computes it over a whole record.
"""

from __future__ import annotations

import math


class RunningHeatInput:
    """The heat input [J/m] at each new sample of the travel speed.

    Args:
        power: the arc's thermal power into the work, efficiency x voltage x current [W].
        window: the moving window of the travel speed [s].
    """

    def __init__(self, power: float, window: float) -> None:
        self.power = power
        self.window = window
        self.times: list[float] = []  # [s]
        self._speeds: list[float] = []  # [m/s]
        self._integral: list[float] = []  # of the speed from the first sample [m]
        self._first = 1  # index of the first time at or after the window's start (it only grows)

    def copy(self) -> RunningHeatInput:
        """An independent copy, to go on from here without changing this one."""
        other = RunningHeatInput(self.power, self.window)
        other.times, other._speeds = list(self.times), list(self._speeds)
        other._integral = list(self._integral)
        other._first = self._first
        return other

    def add(self, t: float, speed: float) -> float:
        """Take the travel speed [m/s] at time t [s] (not before the last); return the heat input there.

        A sample at the last sample's time replaces it (a run's last instant recorded
        twice). Infinite where the mean speed is not positive.
        """
        times, speeds, integral = self.times, self._speeds, self._integral
        if times and t <= times[-1]:
            times.pop(), speeds.pop(), integral.pop()
        integral.append(integral[-1] + 0.5 * (speed + speeds[-1]) * (t - times[-1]) if times else 0.0)
        times.append(t)
        speeds.append(speed)
        start = max(t - self.window, times[0])
        span = t - start
        if span <= 0.0:
            mean = speed
        else:
            k = min(max(self._first, 1), len(times) - 1)
            while times[k] < start:
                k += 1
            self._first = k  # times[k - 1] < start <= times[k]
            weight = (start - times[k - 1]) / (times[k] - times[k - 1])
            before = integral[k - 1] + weight * (integral[k] - integral[k - 1])
            mean = (integral[-1] - before) / span
        return self.power / mean if mean > 0.0 else math.inf
