"""The floor estimated with nothing known about it: a Kalman filter over a window of the floor.

State. The floor near the platform is a cubic B-spline over the knots of a
:class:`~wmm.estimation.knot_window.KnotWindow` (0.0125 m apart, c/16, from the
caster's contact c behind the axle, with a margin, to a few knots ahead: 26 knots), and the state is
``x = [h_0 .. h_N-1, b_tilt, b_gyro, b_accel]``: the knot heights [m], the
tilt sensor's bias [rad], the gyro's [rad/s] and the accelerometer's along the
platform's z [m/s^2]. With ``f`` the spline and u the chord slope,

- ``d0 = f(s)``, ``u(s) = (f(s) - f(s - c)) / c``, ``theta1 = -atan(u)`` (two contacts);
- ``d0dot = f'(s) v``, ``theta1dot = -u'(s) v / (1 + u^2)``, ``u' = (f'(s) - f'(s - c)) / c``.

Process (over the travel, not the time: a standing platform learns nothing new
and forgets nothing). The floor does not move; what is unknown is the floor
ahead. When the axle enters a new knot interval the window slides: the knot
furthest behind is dropped (marginalised) and a knot is added ahead by linear
extrapolation, ``h_new = 2 h_N-1 - h_N-2 + w``, ``w ~ N(0, slope_walk^2 spacing^3)``:
the floor's slope is a random walk over the travel of intensity
``slope_walk`` [rad/sqrt(m)] (0.1 by default: the slope changes by about
0.1 sqrt(0.025) = 0.016 per 0.025 m, as an ISO 8608 class B floor's and the 5 mm,
0.5 m sine's do). The biases are constants. At the start the floor is unknown: the knots' prior is
that random walk run both ways from the axle, plus an unknown level
(``initial_height_std``) and slope (``initial_slope_std``); the biases' priors are
their residuals after calibration.

Measurements (an extended-Kalman update, linearised at the estimate: the tilt, the
gyro and the accelerometer together, each period; a torch height reading on its own;
a reading refers to the travel at its own instant, ``s(t - latency)``, from the kept
odometry; ``v`` and ``a`` are the last period's mean speed and its change, what an IMU
averaging over its output period saw):

- tilt: ``theta1(s(t - tilt_latency)) + b_tilt`` (noise ``tilt_noise_std``, with
  quantisation; the latency is the sensor's low-pass delay);
- gyro: ``theta1dot + b_gyro``;
- accelerometer, along the platform's z: ``f_z = a sin theta1 + (d0ddot + g) cos theta1
  + b_accel`` with ``d0ddot = f''(s) v^2 + f'(s) a``: the curvature of the floor, seen
  also at the wavelengths c, c/2, ... where the chord is blind (and, through ``a``,
  the pitch);
- torch height (through-arc, laser, or the start's fact that the torch sits on
  the seam): ``d0 - p_x sin theta1 + p_z cos theta1`` for the torch tip at
  ``(p_x, p_z)`` in the platform frame (from the measured arm joints).

Limits. A tilt bias is a slope: nothing on the platform tells them apart, so
``b_tilt`` is not observable and the height drifts by ``b_tilt`` per metre
(0.004 deg: 0.07 mm/m), which the covariance grows with; a torch height
sensor bounds it. A reading that is ``None`` or ``nan`` is a dropout: the
filter coasts on the others, and its uncertainty grows with the travel. A
reading at its sensor's range, or whose innovation exceeds ``gate`` standard
deviations (200 by default: gross faults only; a 2 mm floor step gives tens, and a
tighter gate refused it and lost the floor), is refused. Both are reported per
step (:class:`FloorEstimate`); a biased sensor goes through and biases the estimate.

Knot spacing. What bounds the error on hard floors is the spline's resolution,
not the prior: a 2 mm step 0.05 m wide, or a 0.1 m sine (four knots a period at
0.025 m), is not a cubic spline of 0.025 m knots, and the misfit, met again when
the caster crosses the same floor c later, jolts the estimate. At 0.025 m, 20 s
at 0.1 m/s with the lever controller, the 2 mm step gave 1.14 mm peak |e3| after
2 s and the 5 mm, 0.1 m sine 0.57 mm; at 0.0125 m 0.53 and 0.20 mm (the true
floor's: 0.20 and 0.064 mm), the preset's unchanged (0.27, 0.27, 0.12 mm for
lyapunov, qp, lever). Without the closed loop (:func:`~wmm.estimation.run_open_loop`,
0.025 m knots) the observer's own peak torch height error on the step was 0.425 mm,
0.424 mm with a slope walk ten times larger, 0.425 mm with a gate five times wider,
0.185 mm with 0.0125 m knots. A finer window costs a few per cent of an update (its
cost is the number of numpy calls, not the state's length).

Computation. The state and covariance are kept side by side and each period's
readings fused in one sparse update (:mod:`wmm.estimation.sparse_update`); the
window slides by slicing. ``tests/observer_reference.py`` keeps the straightforward
dense form, which every update matches to round-off.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np

from wmm.estimation.floor_estimate import SENSORS, FloorEstimate, trusted_estimate
from wmm.estimation.knot_window import KnotWindow, Weights, bases, basis
from wmm.estimation.observer_settings import ObserverSettings
from wmm.estimation.small_inverse import inverse
from wmm.estimation.sparse_update import RowShape, SparseUpdate, read_along
from wmm.exceptions import ParameterError, check_nonnegative, check_positive
from wmm.sensors.imu import GRAVITY, ImuReading


def _dot(weights: Weights, values: list[float], i: int) -> float:
    """Weights of the knots i - 1 .. i + 2 times their values."""
    return (
        weights[0] * values[i - 1]
        + weights[1] * values[i]
        + weights[2] * values[i + 1]
        + weights[3] * values[i + 2]
    )


def _usable(value: float | None) -> bool:
    return value is not None and math.isfinite(value)


class TerrainObserver:
    """A Kalman filter of the floor from tilt, IMU, odometry and a torch height sensor.

    Args:
        settings: the filter's figures (sensor noise, priors); default: those of
            the project's default sensors, no torch height sensor.

    Call :meth:`start` with the start's one fact (the torch's height), then
    :meth:`step` once per control period.

    The state and its covariance are kept side by side in one array,
    ``[P | x]``: a reading's row ``h`` then gives ``h P`` and ``h x`` in one
    product, and one rank-m product updates both (the cost of a step is the
    number of numpy calls, not their arithmetic).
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
        self._new_knot_variance = figures.slope_walk**2 * figures.knot_spacing**3
        self._max_latency = max(figures.tilt_latency, figures.height_latency)
        self._variances = (figures.tilt_variance, figures.gyro_variance, figures.accel_variance)
        self._gate2 = figures.gate**2
        self._sparse = SparseUpdate(self.size)
        self._A = self._sparse.array(self.size)  # [[P, x], [0, -1]]
        self.P = self._A[: self.size, : self.size]  # views: always updated in place
        self.x = self._A[: self.size, self.size]
        self.reset()

    def reset(self) -> None:
        """Back to the start, the floor unknown: the prior of the module's docstring."""
        figures = self.settings
        self.window.reset()
        x = self.window.positions
        same_side = np.sign(x)[:, None] * np.sign(x)[None, :] > 0.0
        near = np.minimum(np.abs(x)[:, None], np.abs(x)[None, :])
        far = np.maximum(np.abs(x)[:, None], np.abs(x)[None, :])
        walk = np.where(same_side, near**2 * (3.0 * far - near) / 6.0, 0.0)  # integrated Wiener process
        self._A[:] = self._sparse.array(self.size)
        self.P[: self.knots, : self.knots] = (
            figures.initial_height_std**2
            + figures.initial_slope_std**2 * np.outer(x, x)
            + figures.slope_walk**2 * walk
        )
        for index, std in zip(
            self._biases, (figures.tilt_bias_std, figures.gyro_bias_std, figures.accel_bias_std), strict=True
        ):
            self.P[index, index] = std**2
        self.s = 0.0  # [m]
        self.time = 0.0  # [s]
        self.speed = 0.0  # [m/s], the mean over the last step (the platform starts at rest)
        self._past: deque[tuple[float, float]] = deque([(0.0, 0.0)])  # (time [s], travel [m])
        self._inside = self._no_slide_bounds()
        self._axle = self._locate(0.0)  # (interval, place in it) of the axle and the caster
        self._caster = self._locate(-self.caster_offset)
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

        The fact is fused at the first :meth:`step`, after that step's tilt reading:
        the torch's height is nonlinear in the pitch (``p_z cos theta1``), and
        linearised at the prior's level pitch its curvature term ``p_z theta1^2 / 2``
        (0.17 mm for p_z = 0.59 m on a 1.4 deg start) would stay in the floor's
        level for the whole run, the level being seen by nothing else; at the
        measured pitch it is below a micrometre.
        """
        self._fact = (float(torch_height), torch_in_platform, self.s, check_positive("std", std) ** 2)

    def travel_at(self, time: float) -> float:
        """The travel [m] at a past ``time`` [s], interpolated in the kept odometry."""
        past = self._past
        later_t, later_s = past[-1]
        if time >= later_t:
            return later_s
        for index in range(len(past) - 2, -1, -1):
            earlier_t, earlier_s = past[index]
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
        if not (type(dt) is float and 0.0 <= dt < math.inf):  # (the check's call, only when needed)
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
            past = self._past
            past.append((self.time, self.s))
            while len(past) > 2 and past[1][0] < self.time - self._max_latency - dt:
                past.popleft()
            if not self._inside[0] <= self.s < self._inside[1] and self.window.shifts_needed(self.s):
                self._slide()
        self._axle = self._locate(self.s)
        self._caster = self._locate(self.s - self.caster_offset)
        missing: list[str] = []
        rejected: list[str] = []
        *at, moments = self._update_platform(tilt, imu, acceleration, missing, rejected)
        if self._fact is not None:  # the start's fact, at the pitch just read
            height, tip, s_at, variance = self._fact
            self._fact = None
            self._update_height(height, tip, s_at, variance)
            moments = None  # the covariance moved again
        if _usable(torch_height):
            s_height = self.travel_at(self.time - self.settings.height_latency)
            variance = self.settings.height_variance
            self._last_height = self.time
            if self._update_height(float(torch_height), torch_in_platform, s_height, variance):  # type: ignore[arg-type]
                moments = None  # the covariance moved again
            else:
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
        return self._estimate(tuple(missing), tuple(rejected), at, moments)  # type: ignore[arg-type]

    def _slide(self) -> None:
        """Slide the window to the travel: shift the state and its covariance, extrapolate the new knot."""
        shifts = self.window.shifts_needed(self.s)
        A, P, n = self._A, self.P, self.knots
        for _ in range(abs(shifts)):
            if shifts > 0:  # knot k takes knot k + 1; the new last one is extrapolated
                new, end = 2.0 * A[n - 1] - A[n - 2], n - 1
                A[: n - 1] = A[1:n]
                A[end] = new
                new = 2.0 * P[:, n - 1] - P[:, n - 2]
                P[:, : n - 1] = P[:, 1:n]
                P[:, end] = new
            else:
                new, end = 2.0 * A[0] - A[1], 0
                A[1:n] = A[: n - 1]
                A[end] = new
                new = 2.0 * P[:, 0] - P[:, 1]
                P[:, 1:n] = P[:, : n - 1]
                P[:, end] = new
            P[end, end] += self._new_knot_variance
            P[:] = 0.5 * (P + P.T)
            self.window.first += self.window.spacing if shifts > 0 else -self.window.spacing
        self._inside = self._no_slide_bounds()

    def _no_slide_bounds(self) -> tuple[float, float]:
        """Travels [m] well inside which the window needs no slide (at the edges, ask the window)."""
        window, edge = self.window, 1e-9 * self.window.spacing
        back = window.first + window.spacing + window.behind  # below: the caster's knots fall out
        ahead = window.first + (window.count - window.ahead_knots + 1) * window.spacing
        return back + edge, ahead - edge

    def _locate(self, x: float) -> tuple[int, float]:
        position = (x - self.window.first) / self.window.spacing
        i = math.floor(position)
        if not 1 <= i <= self.knots - 3:
            raise ParameterError("x", x, "a point within the observer's knot window (travel too far back)")
        return i, position - i

    def _update_platform(
        self,
        tilt: float | None,
        imu: ImuReading | None,
        acceleration: float,
        missing: list[str],
        rejected: list[str],
    ) -> tuple[Weights, Weights, Weights, Weights, tuple[float, float, float] | None]:
        """Fuse the tilt, the gyro and the accelerometer in one update.

        Each reading is one row over the state, nonzero only on the four knots
        about the axle, the four about the caster and its bias. Two more rows,
        the height at the axle and the chord slope over c, ride along, so that
        the estimate's covariance comes out of the same products.

        Returns:
            The weights of height and slope at the axle and at the caster, and the
            updated (var d0, cov(d0, chord slope), var chord slope), or None if no
            reading was fused.
        """
        figures, c, spacing = self.settings, self.caster_offset, self.window.spacing
        values = self.x.tolist()
        b_tilt, b_gyro, b_accel = self._biases
        i1, t1 = self._axle
        j1, tc = self._caster
        w0, w1, w2 = bases(t1)
        wc0, wc1, _ = bases(tc)
        axle, caster = i1 - 1, j1 - 1
        h_axle, h_caster = _dot(w0, values, i1), _dot(wc0, values, j1)
        # the rows read along: the height at the axle, the chord slope over c
        shapes: list[RowShape] = [((axle,), -1), ((axle, caster), -1)]
        weights = [
            *w0,
            w0[0] / c,
            w0[1] / c,
            w0[2] / c,
            w0[3] / c,
            -wc0[0] / c,
            -wc0[1] / c,
            -wc0[2] / c,
            -wc0[3] / c,
        ]
        names: list[str] = []
        residuals: list[float] = []
        variances: list[float] = []
        if tilt is None or not math.isfinite(tilt):
            missing.append("tilt")
        elif abs(tilt) >= figures.tilt_range:
            rejected.append("tilt")
        else:
            # the pitch a tilt latency back
            s_tilt = self.travel_at(self.time - figures.tilt_latency)
            il, tl = self._locate(s_tilt)
            jl, tlc = self._locate(s_tilt - c)
            wl, wlc = basis(tl, 0), basis(tlc, 0)
            chord = _dot(wl, values, il) - _dot(wlc, values, jl)
            u = chord / c
            k = -1.0 / (1.0 + u * u) / c
            residual = tilt + math.atan(u) - values[b_tilt]
            weights += (
                k * wl[0],
                k * wl[1],
                k * wl[2],
                k * wl[3],
                -k * wlc[0],
                -k * wlc[1],
                -k * wlc[2],
                -k * wlc[3],
            )
            weights.append(residual + k * chord + values[b_tilt])  # e = r + h x
            shapes.append(((il - 1, jl - 1), b_tilt))
            names.append("tilt")
            residuals.append(residual)
            variances.append(self._variances[0])
        u_now = (h_axle - h_caster) / c
        factor_now = 1.0 / (1.0 + u_now * u_now)
        gyro = math.nan if imu is None else imu.pitch_rate
        if not math.isfinite(gyro):
            missing.append("gyro")
        elif abs(gyro) >= figures.gyro_range:
            rejected.append("gyro")
        else:
            k = -self.speed * factor_now / (c * spacing)
            weights += (
                k * w1[0],
                k * w1[1],
                k * w1[2],
                k * w1[3],
                -k * wc1[0],
                -k * wc1[1],
                -k * wc1[2],
                -k * wc1[3],
            )
            weights.append(gyro)  # e = r + h x: the reading itself, the row being linear
            shapes.append(((axle, caster), b_gyro))
            names.append("gyro")
            predicted = k * (_dot(w1, values, i1) - _dot(wc1, values, j1)) + values[b_gyro]
            residuals.append(gyro - predicted)
            variances.append(self._variances[1])
        if imu is None or not (math.isfinite(imu.force_x) and math.isfinite(imu.force_z)):
            missing.append("accel")
        elif max(abs(imu.force_x), abs(imu.force_z)) >= figures.accel_range:
            rejected.append("accel")
        else:
            # f_z = a sin(theta1) + (d0ddot + g) cos(theta1) + b, d0ddot = f'' v^2 + f' a
            v2, a = self.speed * self.speed / spacing**2, acceleration / spacing
            curvature = (
                v2 * w2[0] + a * w1[0],
                v2 * w2[1] + a * w1[1],
                v2 * w2[2] + a * w1[2],
                v2 * w2[3] + a * w1[3],
            )
            up = _dot(curvature, values, i1) + GRAVITY
            pitch_now = -math.atan(u_now)
            sin_p, cos_p = math.sin(pitch_now), math.cos(pitch_now)
            k = -(acceleration * cos_p - up * sin_p) * factor_now / c  # d f_z / du, over c
            weights += (
                cos_p * curvature[0] + k * w0[0],
                cos_p * curvature[1] + k * w0[1],
                cos_p * curvature[2] + k * w0[2],
                cos_p * curvature[3] + k * w0[3],
                -k * wc0[0],
                -k * wc0[1],
                -k * wc0[2],
                -k * wc0[3],
            )
            residual = imu.force_z - (acceleration * sin_p + up * cos_p + values[b_accel])
            weights.append(residual + cos_p * (up - GRAVITY) + k * (h_axle - h_caster) + values[b_accel])
            shapes.append(((axle, caster), b_accel))
            names.append("accel")
            residuals.append(residual)
            variances.append(self._variances[2])
        moments = None
        while names:
            m = len(names)
            layout, T = self._sparse.moments(self._A, tuple(shapes), weights, m)
            gate2 = self._gate2
            S = [T[2 + k][2:] for k in range(m)]
            refused = []
            for k in range(m):
                S[k][k] += variances[k]
                if residuals[k] ** 2 > gate2 * S[k][k]:
                    refused.append(k)
            if refused:  # drop them and build the rows again
                for k in reversed(refused):
                    rejected.append(names.pop(k))
                    del residuals[k], variances[k], shapes[2 + k], weights[12 + 9 * k : 21 + 9 * k]
                continue
            S_inv = inverse(S)
            self._sparse.apply(self._A, layout, S_inv)
            moments = read_along(T, S_inv)
            break
        return w0, w1, wc0, wc1, moments

    def _update_height(
        self, height: float, torch_in_platform: tuple[float, float], s_at: float, variance: float
    ) -> bool:
        """Fuse a torch height reading taken at travel ``s_at``; False if refused (gate, window)."""
        p_x, p_z = (float(value) for value in torch_in_platform)
        c = self.caster_offset
        if not (self.window.covers(s_at) and self.window.covers(s_at - c)):
            return False
        values = self.x.tolist()
        i, t = self._locate(s_at)
        j, tc = self._locate(s_at - c)
        w, wc = basis(t, 0), basis(tc, 0)
        u = (_dot(w, values, i) - _dot(wc, values, j)) / c
        pitch = -math.atan(u)
        sin_p, cos_p = math.sin(pitch), math.cos(pitch)
        scale = (p_x * cos_p + p_z * sin_p) / ((1.0 + u * u) * c)  # d(height)/du / c
        h = [0.0] * self.size
        h[j - 1 : j + 3] = [-scale * weight for weight in wc]
        h[i - 1 : i + 3] = [(1.0 + scale) * weight for weight in w]
        residual = height - (_dot(w, values, i) - p_x * sin_p + p_z * cos_p)
        top = self._A[: self.size]  # [P, x]
        row = np.array(h).dot(top)  # [h P, h x]
        ph = row[: self.size]
        innovation = float(ph @ h) + max(variance, 1e-12)
        if residual * residual > self.settings.gate**2 * innovation:
            return False
        row[self.size] = -residual
        top -= np.outer(ph / innovation, row)
        return True

    def estimate(self, missing: tuple[str, ...] = (), rejected: tuple[str, ...] = ()) -> FloorEstimate:
        """The belief at the current travel, and the flags of the last step."""
        return self._estimate(missing, rejected)

    def _estimate(
        self,
        missing: tuple[str, ...],
        rejected: tuple[str, ...],
        at: tuple[Weights, Weights, Weights, Weights] | None = None,
        moments: tuple[float, float, float] | None = None,
    ) -> FloorEstimate:
        """The estimate at the current travel.

        Args:
            missing: the sensors without a usable reading this step.
            rejected: the sensors whose reading was refused.
            at: the weights of height and slope at the axle and at the caster, if known.
            moments: (var d0, cov(d0, u), var u) of the chord slope u, if known; else from P.
        """
        s, c, spacing, values = self.s, self.caster_offset, self.window.spacing, self.x.tolist()
        (i, t_axle), (j, t_caster) = self._axle, self._caster
        if at is None:
            (w, w1, _), (wc, wc1, _) = bases(t_axle), bases(t_caster)
        else:
            w, w1, wc, wc1 = at
        d0 = _dot(w, values, i)
        u = (d0 - _dot(wc, values, j)) / c
        factor = 1.0 / (1.0 + u * u)
        rise = _dot(w1, values, i)  # slope at the axle times the spacing
        slope = rise / spacing
        pitch_gradient = -factor * (rise - _dot(wc1, values, j)) / (c * spacing)
        if moments is None:
            G = np.zeros((2, self.size))
            G[0, i - 1 : i + 3] = w
            G[1, i - 1 : i + 3] = [weight / c for weight in w]
            G[1, j - 1 : j + 3] = [-weight / c for weight in wc]
            (var_d0, cov), (_, var_u) = (G @ self.P @ G.T).tolist()
        else:
            var_d0, cov, var_u = moments
        # theta1 = -atan(u): d theta1 / du = -factor
        p00, p01, p11 = var_d0, -factor * cov, factor * factor * var_u
        return trusted_estimate(
            s=s,
            d0=d0,
            theta1=-math.atan(u),
            d0_gradient=slope,
            theta1_gradient=pitch_gradient,
            d0_dot=slope * self.speed,
            theta1_dot=pitch_gradient * self.speed,
            d0_std=math.sqrt(max(p00, 0.0)),
            theta1_std=math.sqrt(max(p11, 0.0)),
            covariance=(p00, p01, p01, p11),
            tilt_bias=values[self._biases[0]],
            missing=missing,
            rejected=rejected,
        )

    def unusable_reason(self) -> str | None:
        """Why the estimate can no longer be used (not finite, too uncertain), or None."""
        if not np.isfinite(self._A).all():
            return "the floor estimate is not finite"
        d0_std = self.estimate().d0_std
        if d0_std > self.settings.max_height_std:
            limit = self.settings.max_height_std
            return f"the floor height is uncertain to {d0_std * 1e3:.2f} mm (> {limit * 1e3:.2f} mm)"
        return None
