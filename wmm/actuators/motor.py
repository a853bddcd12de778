"""A geared DC motor as the thesis models it (3.3, 3.4), and the first-order motor it idealises.

The thesis's model (3.3) is static: the shaft speed follows the average armature
voltage at once, ``w = K V`` with K = 274 rpm/V measured on the prototype, so that
``wdot = K u`` with ``u = Vdot`` (3.4). A real permanent-magnet DC motor lags: with
the armature inductance neglected (its time constant L/R is well under 1 ms for a
15 W motor, far below the DSP's 10 ms period), Kirchhoff and Newton give::

    tau_m wdot = K V - (1 + beta) w - w_c sgn(w)

with the mechanical time constant ``tau_m = J R / (K_t K_e)`` [s], the viscous ratio
``beta = b R / (K_t K_e)`` [-] (viscous friction b against the back-emf's damping) and
the Coulomb friction expressed as the speed it costs, ``w_c = tau_c R / (K_t K_e)``
[rad/s at the motor shaft]. With ``tau_m = beta = w_c = 0`` it is the thesis's model.

Everything here is at the **output shaft** of a gearbox of ratio N (motor turns per
output turn): the output speed is ``w / N`` and the gain ``K / N``. MODEL.md section 1
assumes 1:30 for the wheels and 1:100 for the arm joints (:meth:`MotorModel.wheel`,
:meth:`MotorModel.arm`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from wmm.exceptions import ParameterError, check_nonnegative, check_positive

#: rpm to rad/s.
RPM = 2.0 * math.pi / 60.0
#: The thesis's motor constant, 274 rpm/V at the motor shaft (3.3), in rad/s per V.
THESIS_SPEED_CONSTANT = 274.0 * RPM
#: The prototype's supply (15 W / 24 V motors, ch. 3 and 4.2) [V].
THESIS_SUPPLY = 24.0
#: Assumed gearboxes (MODEL.md section 1): motor turns per output turn.
WHEEL_GEAR_RATIO = 30.0
ARM_GEAR_RATIO = 100.0


@dataclass(frozen=True)
class MotorModel:
    """A DC motor behind a gearbox, seen from the output shaft.

    Attributes:
        speed_constant: K, no-load motor speed per volt [rad/s/V] at the motor shaft (3.3).
        supply_voltage: the H-bridge's supply [V]; the largest average voltage.
        gear_ratio: N, motor turns per output turn [-] (>= 1 for a reducer).
        time_constant: mechanical time constant tau_m [s]; 0 for the thesis's static model.
        viscous_ratio: beta, viscous friction over back-emf damping [-].
        coulomb_speed: w_c, Coulomb friction as a speed at the motor shaft [rad/s].
    """

    speed_constant: float = THESIS_SPEED_CONSTANT
    supply_voltage: float = THESIS_SUPPLY
    gear_ratio: float = WHEEL_GEAR_RATIO
    time_constant: float = 0.0
    viscous_ratio: float = 0.0
    coulomb_speed: float = 0.0

    def __post_init__(self) -> None:
        for name in ("speed_constant", "supply_voltage", "gear_ratio"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("time_constant", "viscous_ratio", "coulomb_speed"):
            object.__setattr__(self, name, check_nonnegative(name, getattr(self, name)))

    @classmethod
    def wheel(cls, **changes: float) -> MotorModel:
        """The thesis's motor behind the assumed 1:30 wheel gearbox."""
        return cls(**{"gear_ratio": WHEEL_GEAR_RATIO, **changes})

    @classmethod
    def arm(cls, **changes: float) -> MotorModel:
        """The thesis's motor behind the assumed 1:100 arm gearbox."""
        return cls(**{"gear_ratio": ARM_GEAR_RATIO, **changes})

    @classmethod
    def typical(cls, gear_ratio: float = WHEEL_GEAR_RATIO) -> MotorModel:
        """A first-order stand-in for a real 15 W / 24 V motor (assumed values, not the thesis's).

        tau_m = 15 ms, beta = 0.05 and w_c = 20 rad/s at the motor shaft (about 3 % of
        the no-load speed): typical catalogue values for this motor class.
        """
        return cls(gear_ratio=gear_ratio, time_constant=0.015, viscous_ratio=0.05, coulomb_speed=20.0)

    @property
    def ideal(self) -> bool:
        """True for the thesis's static model ``w = K V`` (no lag, no friction)."""
        return self.time_constant == 0.0 and self.viscous_ratio == 0.0 and self.coulomb_speed == 0.0

    @property
    def output_gain(self) -> float:
        """K / N: output speed per volt [rad/s/V] (3.3 at the output shaft)."""
        return self.speed_constant / self.gear_ratio

    @property
    def max_output_speed(self) -> float:
        """Steady output speed at the full supply [rad/s] (viscous and Coulomb losses included)."""
        motor = (self.speed_constant * self.supply_voltage - self.coulomb_speed) / (1.0 + self.viscous_ratio)
        return max(motor, 0.0) / self.gear_ratio

    def check_reachable(self, speed: float, *, name: str = "speed") -> float:
        """Return ``speed`` [rad/s at the output] if the supply can hold it, else raise.

        Raises:
            ParameterError: if ``|speed|`` exceeds :attr:`max_output_speed`; the message
                names the value, the supply and the gear ratio.
        """
        if abs(speed) > self.max_output_speed * (1.0 + 1e-12):
            expected = (
                f"|{name}| <= {self.max_output_speed:.6g} rad/s, what {self.supply_voltage:g} V gives "
                f"through 1:{self.gear_ratio:g} (raise the supply or the gear ratio)"
            )
            raise ParameterError(name, speed, expected)
        return speed

    def steady_voltage(self, speed: float) -> float:
        """The average voltage [V] that holds the output at ``speed`` [rad/s] in steady state."""
        motor = speed * self.gear_ratio
        friction = self.coulomb_speed * (1.0 if motor > 0.0 else -1.0 if motor < 0.0 else 0.0)
        return ((1.0 + self.viscous_ratio) * motor + friction) / self.speed_constant

    def advance(self, speed: float, voltage: float, h: float) -> tuple[float, float]:
        """Output speed after ``h`` [s] at a held ``voltage`` [V], and its mean over the step.

        The static model jumps to ``K V / N``; the first-order one is solved exactly for
        the held voltage, with the friction's sign taken at the start of the step. A
        motor at rest stays at rest while ``K |V| <= w_c`` (stiction), and one that
        friction would drive through zero stops there.

        Args:
            speed: output speed at the start [rad/s].
            voltage: average voltage held over the step [V].
            h: step [s], > 0.

        Returns:
            ``(speed at the end, mean speed over the step)`` [rad/s at the output].
        """
        n = self.gear_ratio
        drive = self.speed_constant * voltage  # [rad/s at the motor]
        if self.time_constant == 0.0:
            steady = self._steady(speed * n, drive) / n
            return steady, steady
        motor = speed * n
        if motor == 0.0 and abs(drive) <= self.coulomb_speed:
            return 0.0, 0.0
        steady = self._steady(motor, drive)
        a = (1.0 + self.viscous_ratio) / self.time_constant
        decay = math.exp(-a * h)
        end = steady + (motor - steady) * decay
        mean = steady + (motor - steady) * (1.0 - decay) / (a * h)
        sign = motor if motor != 0.0 else drive
        if end * sign < 0.0 and abs(drive) <= self.coulomb_speed:
            end = 0.0  # friction stops the motor; it does not reverse it
            mean = max(mean, 0.0) if sign > 0.0 else min(mean, 0.0)
        return end / n, mean / n

    def _steady(self, motor: float, drive: float) -> float:
        """Steady motor speed for a drive ``K V`` [rad/s], friction signed by the motion (or the drive)."""
        sign = motor if motor != 0.0 else drive
        friction = self.coulomb_speed * (1.0 if sign > 0.0 else -1.0 if sign < 0.0 else 0.0)
        if self.coulomb_speed and motor == 0.0 and abs(drive) <= self.coulomb_speed:
            return 0.0
        return (drive - friction) / (1.0 + self.viscous_ratio)
