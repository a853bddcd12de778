"""Seeded random floors with the displacement spectrum of ISO 8608.

ISO 8608 classes road roughness by the one-sided displacement power spectral
density ``G_d(n) = G_d(n0) (n / n0)^-w`` with ``n`` the spatial frequency
[cycles/m], ``n0 = 0.1 cycles/m`` and waviness ``w = 2``. The realisation is the
standard one (ISO 8608 annex, also Tyan et al. 2009): a sum of cosines on the
frequency grid ``n_k = k / length`` with amplitude ``sqrt(2 G_d(n_k) dn)``,
``dn = 1 / length``, and independent uniform random phases. The variance over any
band is then the integral of ``G_d`` over it (up to the grid's quadrature), for
every seed; only the phases are random.

Roads are coarse for a welding robot: class A (the smoothest, ``G_d(n0) = 16e-6
m^3``) realised over 10 m between 0.1 and 10 cycles/m has 1.6 mm rms height. A
levelled factory floor is far smoother; :meth:`RandomProfile.industrial_floor`
scales the class A spectrum by 1/16 in power (1/4 in amplitude): 0.4 mm rms over
the same band. That preset is our
assumption, not a standard; DIN 18202 (flatness tolerances of floors) allows
several millimetres under a 1 m straightedge, so a real floor may be rougher.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wmm.exceptions import ParameterError, UnknownParameter, check_positive
from wmm.terrain.fourier import FourierProfile
from wmm.terrain.profile import FloatArray, TerrainProfile

#: Reference spatial frequency n0 of ISO 8608 [cycles/m].
REFERENCE_FREQUENCY = 0.1
#: Geometric-mean G_d(n0) of each ISO 8608 class [m^3].
ROAD_CLASSES = {
    "A": 16e-6,
    "B": 64e-6,
    "C": 256e-6,
    "D": 1024e-6,
    "E": 4096e-6,
    "F": 16384e-6,
    "G": 65536e-6,
    "H": 262144e-6,
}
#: G_d(n0) of the industrial floor preset [m^3]: class A / 16 (an assumption).
INDUSTRIAL_FLOOR_ROUGHNESS = ROAD_CLASSES["A"] / 16.0


@dataclass(frozen=True)
class RandomProfile(TerrainProfile):
    """A finite random floor: a realisation of a displacement spectrum on ``[0, length]``.

    Build it with :meth:`iso8608` or :meth:`industrial_floor`. The realisation is
    periodic in ``length`` (its frequencies are multiples of 1 / length); it is
    defined on ``[0, length]`` only, unless ``periodic`` is set, because the
    repetition is an artefact of the realisation, not a property of the floor.
    With the two-contact model the caster sits ``c`` behind the axle, so start
    the platform at ``s >= c`` or set ``periodic``.

    Attributes:
        series: the floor as a Fourier series of period ``length``.
        roughness: G_d(n0) [m^3].
        waviness: the exponent w [-].
        band: (lowest, highest) spatial frequency realised [cycles/m].
        seed: the seed of the random phases.
        periodic: whether evaluation beyond [0, length] repeats the floor.
    """

    series: FourierProfile
    roughness: float
    waviness: float
    band: tuple[float, float]
    seed: int
    periodic: bool = False

    @property
    def length(self) -> float:
        """Length of the realisation [m]."""
        return self.series.length

    @property
    def domain(self) -> tuple[float, float]:
        """``[0, length]``, or all distances if periodic [m]."""
        return (-math.inf, math.inf) if self.periodic else (0.0, self.length)

    def psd(self, n: ArrayLike) -> FloatArray:
        """Return the target one-sided displacement PSD G_d(n) [m^3] at ``n`` [cycles/m]."""
        frequencies = np.asarray(n, dtype=np.float64)
        return self.roughness * (frequencies / REFERENCE_FREQUENCY) ** -self.waviness

    def _derivative(self, s: FloatArray, order: int) -> FloatArray:
        return self.series._derivative(s, order)

    @classmethod
    def iso8608(
        cls,
        road_class: str | None = None,
        *,
        roughness: float | None = None,
        length: float = 10.0,
        seed: int = 0,
        waviness: float = 2.0,
        n_min: float | None = None,
        n_max: float = 10.0,
        periodic: bool = False,
    ) -> RandomProfile:
        """Realise an ISO 8608 floor.

        Args:
            road_class: "A" (smoothest) to "H"; or give ``roughness`` instead.
            roughness: G_d(n0) [m^3], instead of a class.
            length: length of the realisation [m]; the frequency step is 1 / length.
            seed: seed of the random phases; equal seeds give equal floors.
            waviness: exponent w of the spectrum [-] (2 in ISO 8608).
            n_min: lowest frequency [cycles/m]; default 1 / length.
            n_max: highest frequency [cycles/m]; default 10 (wavelengths down to
                0.1 m, half the caster offset; a 25 mm wheel filters shorter ones).
            periodic: allow evaluation beyond [0, length] (the floor repeats).

        Raises:
            ParameterError: neither or both of class and roughness, an unknown
                class, or a band with no frequency on the grid.
        """
        if (road_class is None) == (roughness is None):
            raise ParameterError("road_class", road_class, "a class A..H or a roughness, not both")
        if road_class is not None:
            key = str(road_class).upper()
            if key not in ROAD_CLASSES:
                raise UnknownParameter(str(road_class), ROAD_CLASSES)
            level = ROAD_CLASSES[key]
        else:
            level = check_positive("roughness", roughness)  # type: ignore[arg-type]
        length = check_positive("length", length)
        waviness = check_positive("waviness", waviness)
        lowest = 1.0 / length if n_min is None else check_positive("n_min", n_min)
        highest = check_positive("n_max", n_max)
        first, last = max(1, math.ceil(lowest * length - 1e-9)), math.floor(highest * length + 1e-9)
        if last < first:
            raise ParameterError(
                "n_max",
                n_max,
                f"a band [n_min, n_max] holding a multiple of 1/length = {1 / length:g}",
            )
        if not isinstance(seed, (int, np.integer)):
            raise ParameterError("seed", seed, "an integer")
        # one phase per grid frequency 1..last, so that the band does not reshuffle them
        phases = np.random.default_rng(int(seed)).uniform(0.0, 2.0 * math.pi, size=last)
        harmonics = np.arange(1, last + 1)
        frequencies = harmonics / length
        spectrum = level * (frequencies / REFERENCE_FREQUENCY) ** -waviness
        amplitudes = np.where(harmonics >= first, np.sqrt(2.0 * spectrum / length), 0.0)
        # A cos(c_k x + phi) = (2/L) (a_k cos c_k x + b_k sin c_k x)
        series = FourierProfile(
            length=length,
            a=tuple((0.5 * length * amplitudes * np.cos(phases)).tolist()),
            b=tuple((-0.5 * length * amplitudes * np.sin(phases)).tolist()),
        )
        return cls(
            series=series,
            roughness=level,
            waviness=waviness,
            band=(first / length, last / length),
            seed=int(seed),
            periodic=bool(periodic),
        )

    @classmethod
    def industrial_floor(
        cls,
        *,
        length: float = 10.0,
        seed: int = 0,
        n_min: float | None = None,
        n_max: float = 10.0,
        periodic: bool = False,
    ) -> RandomProfile:
        """Realise the smooth factory-floor preset (see the module docstring).

        Args:
            length: length of the realisation [m].
            seed: seed of the random phases.
            n_min: lowest frequency [cycles/m]; default 1 / length.
            n_max: highest frequency [cycles/m].
            periodic: allow evaluation beyond [0, length].
        """
        return cls.iso8608(
            roughness=INDUSTRIAL_FLOOR_ROUGHNESS,
            length=length,
            seed=seed,
            n_min=n_min,
            n_max=n_max,
            periodic=periodic,
        )
