"""A frozen copy of the terrain observer's update before it was made fast (sparse rows, one update).

Kept only for tests/test_observer_reference.py, which checks that the fast observer
gives the same estimates and covariance, to round-off, on the same readings. It is the
straightforward dense form: every product over the whole state, the window slid by
``A P A^T``. Do not edit it except to follow a deliberate change of the model, and say so.
"""

# ruff: noqa
# mypy: ignore-errors

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence

import numpy as np

from wmm.estimation.floor_estimate import SENSORS, FloorEstimate
from wmm.estimation.knot_window import KnotWindow
from wmm.estimation.observer_settings import ObserverSettings
from wmm.estimation.small_inverse import inverse
from wmm.exceptions import ParameterError, check_nonnegative, check_positive
from wmm.sensors.imu import GRAVITY, ImuReading

Weights = tuple[float, float, float, float]
Row = Sequence[float]


def basis(t: float, order: int) -> tuple[float, float, float, float]:
    """The uniform cubic B-spline's weights of the knots i - 1 .. i + 2 at t, per unit spacing."""
    u = 1.0 - t
    if order == 0:
        t2 = t * t
        t3 = t2 * t
        return (
            u * u * u / 6.0,
            (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
            (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
            t3 / 6.0,
        )
    if order == 1:
        t2 = t * t
        return (-0.5 * u * u, 1.5 * t2 - 2.0 * t, -1.5 * t2 + t + 0.5, 0.5 * t2)
    return (u, 3.0 * t - 2.0, 1.0 - 3.0 * t, t)


def _dot(weights: Row, values: list[float], i: int) -> float:
    """Weights of the knots i - 1 .. i + 2 times their values."""
    return (
        weights[0] * values[i - 1]
        + weights[1] * values[i]
        + weights[2] * values[i + 1]
        + weights[3] * values[i + 2]
    )


def _usable(value: float | None) -> bool:
    return value is not None and math.isfinite(value)


class ReferenceObserver:
    """A Kalman filter of the floor from tilt, IMU, odometry and a torch height sensor.

    Args:
        settings: the filter's figures (sensor noise, priors); default: those of
            the project's default sensors, no torch height sensor.

    Call :meth:`start` with the start's one fact (the torch's height), then
    :meth:`step` once per control period.
    """

    def __init__(self, settings: ObserverSettings | None = None) -> None:
        if settings is not None and not isinstance(settings, ObserverSettings):
            raise ParameterError("settings", settings, "an ObserverSettings or None")
        self.settings = figures = ObserverSettings() if settings is None else settings
        self.caster_offset = figures.caster_offset
        self.window = KnotWindow(figures.knot_spacing, figures.caster_offset + figures.margin)
        self.knots = n = self.window.count
        self.size = n + 3
        self._biases = (n, n + 1, n + 2)  # tilt [rad], gyro [rad/s], accelerometer [m/s^2]
        self._forward, self._backward = self._slide_matrices()
        self._new_knot_variance = figures.slope_walk**2 * figures.knot_spacing**3
        self._max_latency = max(figures.tilt_latency, figures.height_latency)
        self._H = np.zeros((3, self.size))
        self._G = np.zeros((2, self.size))
        self.reset()

    def _slide_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """X' = A x when the window slides one knot forward / back (new knot extrapolated)."""
        n = self.knots
        forward = np.eye(self.size, k=1)
        backward = np.eye(self.size, k=-1)
        forward[n - 1, :] = backward[0, :] = 0.0
        forward[n - 1, n - 1], forward[n - 1, n - 2] = 2.0, -1.0
        backward[0, 0], backward[0, 1] = 2.0, -1.0
        for j in range(n, self.size):
            forward[j, :] = backward[j, :] = 0.0
            forward[j, j] = backward[j, j] = 1.0
        return forward, backward

    def reset(self) -> None:
        """Back to the start, the floor unknown: the prior of the module's docstring."""
        figures = self.settings
        self.window.reset()
        x = self.window.positions
        same_side = np.sign(x)[:, None] * np.sign(x)[None, :] > 0.0
        near = np.minimum(np.abs(x)[:, None], np.abs(x)[None, :])
        far = np.maximum(np.abs(x)[:, None], np.abs(x)[None, :])
        walk = np.where(same_side, near**2 * (3.0 * far - near) / 6.0, 0.0)  # integrated Wiener process
        self.P = np.zeros((self.size, self.size))
        self.P[: self.knots, : self.knots] = (
            figures.initial_height_std**2
            + figures.initial_slope_std**2 * np.outer(x, x)
            + figures.slope_walk**2 * walk
        )
        for index, std in zip(
            self._biases, (figures.tilt_bias_std, figures.gyro_bias_std, figures.accel_bias_std), strict=True
        ):
            self.P[index, index] = std**2
        self.x = np.zeros(self.size)
        self.s = 0.0  # [m]
        self.time = 0.0  # [s]
        self.speed = 0.0  # [m/s], the mean over the last step (the platform starts at rest)
        self._past: deque[tuple[float, float]] = deque([(0.0, 0.0)])  # (time [s], travel [m])
        self._last_height = 0.0  # time of the last torch height reading [s]
        self._fact: tuple[float, tuple[float, float], float, float] | None = None  # the start's, until fused
        self.rejections = dict.fromkeys(SENSORS, 0)
        self.dropouts = dict.fromkeys(SENSORS, 0)

    def start(
        self, torch_height: float, torch_in_platform: tuple[float, float], *, std: float = 1e-5
    ) -> None:
        """Take the start's one fact: the torch tip's height [m] in the floor's frame at s = 0.

        Args:
            torch_height: the tip's height (the seam's height minus the initial e3) [m].
            torch_in_platform: (p_x, p_z), the tip in the platform frame at C [m].
            std: how well the welder set the torch [m], > 0.

        Kept and fused at the first :meth:`step`, after its tilt reading, as the fast form does.
        """
        self._fact = (float(torch_height), torch_in_platform, self.s, check_positive("std", std) ** 2)

    def travel_at(self, time: float) -> float:
        """The travel [m] at a past ``time`` [s], interpolated in the kept odometry."""
        later_t, later_s = self._past[-1]
        if time >= later_t:
            return later_s
        for earlier_t, earlier_s in reversed(self._past):
            if earlier_t <= time:
                return earlier_s + (later_s - earlier_s) * (time - earlier_t) / (later_t - earlier_t)
            later_t, later_s = earlier_t, earlier_s
        return later_s

    def step(
        self,
        dt: float,
        ds: float,
        *,
        tilt: float | None = None,
        imu: ImuReading | None = None,
        torch_height: float | None = None,
        torch_in_platform: tuple[float, float] = (0.0, 0.0),
    ) -> FloorEstimate:
        """Advance by ``dt`` [s] and ``ds`` [m] of odometry, then take the readings in.

        Args:
            dt: time since the previous step [s], >= 0 (0: readings at the same instant).
            ds: travel since the previous step (odometry) [m], 0 when ``dt`` is.
            tilt: the tilt sensor's pitch [rad], or None/nan for none.
            imu: the IMU's sample, or None for none (a nan channel is a dropout).
            torch_height: a torch height reading in the floor's frame [m], or None/nan.
            torch_in_platform: (p_x, p_z) of the tip in the platform frame [m] when
                the height reading was taken.

        Returns:
            The estimate at the new travel.
        """
        dt = check_nonnegative("dt", dt)
        if not math.isfinite(ds) or (dt == 0.0 and ds != 0.0):
            raise ParameterError("ds", ds, "a finite odometry step [m] (0 when dt = 0)")
        acceleration = 0.0
        if dt > 0.0:
            # the IMU averages over its output period: the step's mean speed and the
            # change of mean speed over the step are what it saw
            mean_speed = ds / dt
            acceleration = (mean_speed - self.speed) / dt
            self.speed = mean_speed
            self.time += dt
            self.s += ds
            self._past.append((self.time, self.s))
            while len(self._past) > 2 and self._past[1][0] < self.time - self._max_latency - dt:
                self._past.popleft()
            self._slide()
        missing: list[str] = []
        rejected: list[str] = []
        self._update_platform(tilt, imu, acceleration, missing, rejected)
        if self._fact is not None:  # the start's fact, at the pitch just read
            height, tip, s_at, variance = self._fact
            self._fact = None
            self._update_height(height, tip, s_at, variance)
        if _usable(torch_height):
            s_height = self.travel_at(self.time - self.settings.height_latency)
            variance = self.settings.height_variance
            self._last_height = self.time
            if not self._update_height(float(torch_height), torch_in_platform, s_height, variance):  # type: ignore[arg-type]
                rejected.append("height")
        elif (
            self.settings.height_noise_std > 0.0
            and self.time - self._last_height > 1.5 * self.settings.height_period
        ):
            missing.append("height")
        for name in missing:
            self.dropouts[name] += 1
        for name in rejected:
            self.rejections[name] += 1
        return self.estimate(tuple(missing), tuple(rejected))

    def _slide(self) -> None:
        shifts = self.window.shifts_needed(self.s)
        for _ in range(abs(shifts)):
            move = self._forward if shifts > 0 else self._backward
            self.x = move @ self.x
            self.P = move @ self.P @ move.T
            end = self.knots - 1 if shifts > 0 else 0
            self.P[end, end] += self._new_knot_variance
            self.P = 0.5 * (self.P + self.P.T)
            self.window.first += self.window.spacing if shifts > 0 else -self.window.spacing

    def _locate(self, x: float) -> tuple[int, float]:
        i, t = self.window.interval(x)
        if not 1 <= i <= self.knots - 3:
            raise ParameterError("x", x, "a point within the observer's knot window (travel too far back)")
        return i, t

    def _weights(self, x: float, order: int) -> tuple[int, Weights]:
        i, t = self._locate(x)
        return i, basis(t, order)

    def _update_platform(
        self,
        tilt: float | None,
        imu: ImuReading | None,
        acceleration: float,
        missing: list[str],
        rejected: list[str],
    ) -> None:
        """Fuse the tilt, the gyro and the accelerometer in one update (rows of H)."""
        figures, c, spacing = self.settings, self.caster_offset, self.window.spacing
        values = self.x.tolist()
        b_tilt, b_gyro, b_accel = self._biases
        s_tilt = self.travel_at(self.time - figures.tilt_latency) if _usable(tilt) else self.s
        il, wl = self._weights(s_tilt, 0)
        jl, wlc = self._weights(s_tilt - c, 0)
        u = (_dot(wl, values, il) - _dot(wlc, values, jl)) / c
        factor = 1.0 / (1.0 + u * u)
        pitch = -math.atan(u)
        H = self._H
        H.fill(0.0)
        rows: list[tuple[float, float, int, str]] = []  # (residual, variance, row of H, sensor)
        if not _usable(tilt):
            missing.append("tilt")
        elif abs(tilt) >= figures.tilt_range:  # type: ignore[arg-type]
            rejected.append("tilt")
        else:
            k = len(rows)
            scale = -factor / c
            H[k, il - 1 : il + 3] = [scale * w for w in wl]
            H[k, jl - 1 : jl + 3] = [-scale * w for w in wlc]
            H[k, b_tilt] = 1.0
            rows.append((tilt - pitch - values[b_tilt], figures.tilt_variance, k, "tilt"))  # type: ignore[operator]
        # the platform's pitch at the axle now (not a tilt latency back), for the IMU
        i1, t1 = self._locate(self.s)
        j1, tc = self._locate(self.s - c)
        w0, w1, wc0, wc1 = basis(t1, 0), basis(t1, 1), basis(tc, 0), basis(tc, 1)
        u_now = (_dot(w0, values, i1) - _dot(wc0, values, j1)) / c
        factor_now = 1.0 / (1.0 + u_now * u_now)
        pitch_now = -math.atan(u_now)
        gyro = None if imu is None else imu.pitch_rate
        if not _usable(gyro):
            missing.append("gyro")
        elif abs(gyro) >= figures.gyro_range:  # type: ignore[arg-type]
            rejected.append("gyro")
        else:
            k = len(rows)
            scale = -self.speed * factor_now / (c * spacing)
            H[k, i1 - 1 : i1 + 3] = [scale * w for w in w1]
            H[k, j1 - 1 : j1 + 3] = [-scale * w for w in wc1]
            H[k, b_gyro] = 1.0
            predicted = scale * (_dot(w1, values, i1) - _dot(wc1, values, j1)) + values[b_gyro]
            rows.append((gyro - predicted, figures.gyro_variance, k, "gyro"))
        if imu is None or not (_usable(imu.force_x) and _usable(imu.force_z)):
            missing.append("accel")
        elif max(abs(imu.force_x), abs(imu.force_z)) >= figures.accel_range:
            rejected.append("accel")
        else:
            # f_z = a sin(theta1) + (d0ddot + g) cos(theta1) + b, d0ddot = f'' v^2 + f' a
            w2 = basis(t1, 2)
            k = len(rows)
            v2, a = self.speed * self.speed / spacing**2, acceleration / spacing
            curvature = [v2 * p + a * q for p, q in zip(w2, w1, strict=True)]
            up = _dot(curvature, values, i1) + GRAVITY
            sin_p, cos_p = math.sin(pitch_now), math.cos(pitch_now)
            per_u = -(acceleration * cos_p - up * sin_p) * factor_now / c  # d f_z / du, over c
            H[k, i1 - 1 : i1 + 3] = [cos_p * p + per_u * q for p, q in zip(curvature, w0, strict=True)]
            H[k, j1 - 1 : j1 + 3] = [-per_u * q for q in wc0]
            H[k, b_accel] = 1.0
            predicted = acceleration * sin_p + up * cos_p + values[b_accel]
            rows.append((imu.force_z - predicted, figures.accel_variance, k, "accel"))
        while rows:
            m = len(rows)
            Hm = (
                H[:m]
                if all(row[2] == index for index, row in enumerate(rows))
                else H[[row[2] for row in rows]]
            )
            PHt = self.P @ Hm.T
            S = (Hm @ PHt).tolist()
            gate = figures.gate**2
            refused = [
                index for index, row in enumerate(rows) if row[0] ** 2 > gate * (S[index][index] + row[1])
            ]
            if not refused:
                for index, row in enumerate(rows):
                    S[index][index] += row[1]
                gain = PHt @ np.array(inverse(S))
                self.x += gain @ np.array([row[0] for row in rows])
                self.P -= gain @ PHt.T
                return
            for index in reversed(refused):
                rejected.append(rows[index][3])
                del rows[index]

    def _update_height(
        self, height: float, torch_in_platform: tuple[float, float], s_at: float, variance: float
    ) -> bool:
        """Fuse a torch height reading taken at travel ``s_at``; False if refused (gate, window)."""
        p_x, p_z = (float(value) for value in torch_in_platform)
        c = self.caster_offset
        if not (self.window.covers(s_at) and self.window.covers(s_at - c)):
            return False
        values = self.x.tolist()
        i, w = self._weights(s_at, 0)
        j, wc = self._weights(s_at - c, 0)
        u = (_dot(w, values, i) - _dot(wc, values, j)) / c
        pitch = -math.atan(u)
        sin_p, cos_p = math.sin(pitch), math.cos(pitch)
        scale = (p_x * cos_p + p_z * sin_p) / ((1.0 + u * u) * c)  # d(height)/du / c
        h = np.zeros(self.size)
        h[j - 1 : j + 3] = [-scale * weight for weight in wc]
        h[i - 1 : i + 3] = [(1.0 + scale) * weight for weight in w]
        residual = height - (_dot(w, values, i) - p_x * sin_p + p_z * cos_p)
        ph = self.P @ h
        innovation = float(h @ ph) + max(variance, 1e-12)
        if residual * residual > self.settings.gate**2 * innovation:
            return False
        gain = ph / innovation
        self.x += gain * residual
        self.P -= np.outer(gain, ph)
        return True

    def estimate(self, missing: tuple[str, ...] = (), rejected: tuple[str, ...] = ()) -> FloorEstimate:
        """The belief at the current travel, and the flags of the last step."""
        s, c, values = self.s, self.caster_offset, self.x.tolist()
        i, t_axle = self._locate(s)
        j, t_caster = self._locate(s - c)
        w, wc, w1, wc1 = basis(t_axle, 0), basis(t_caster, 0), basis(t_axle, 1), basis(t_caster, 1)
        d0 = _dot(w, values, i)
        u = (d0 - _dot(wc, values, j)) / c
        factor = 1.0 / (1.0 + u * u)
        slope = _dot(w1, values, i) / self.window.spacing
        pitch_gradient = -factor * (_dot(w1, values, i) - _dot(wc1, values, j)) / (c * self.window.spacing)
        G = self._G
        G.fill(0.0)
        G[0, i - 1 : i + 3] = w
        G[1, i - 1 : i + 3] = [-factor / c * weight for weight in w]
        G[1, j - 1 : j + 3] = [factor / c * weight for weight in wc]
        (p00, p01), (p10, p11) = (G @ self.P @ G.T).tolist()
        return FloorEstimate(
            s=s,
            d0=d0,
            theta1=-math.atan(u),
            d0_gradient=slope,
            theta1_gradient=pitch_gradient,
            d0_dot=slope * self.speed,
            theta1_dot=pitch_gradient * self.speed,
            d0_std=math.sqrt(max(p00, 0.0)),
            theta1_std=math.sqrt(max(p11, 0.0)),
            covariance=(p00, p01, p10, p11),
            tilt_bias=values[self._biases[0]],
            missing=missing,
            rejected=rejected,
        )

    def unusable_reason(self) -> str | None:
        """Why the estimate can no longer be used (not finite, too uncertain), or None."""
        if not (np.isfinite(self.x).all() and np.isfinite(self.P).all()):
            return "the floor estimate is not finite"
        d0_std = self.estimate().d0_std
        if d0_std > self.settings.max_height_std:
            limit = self.settings.max_height_std
            return f"the floor height is uncertain to {d0_std * 1e3:.2f} mm (> {limit * 1e3:.2f} mm)"
        return None
