"""What a real AMB controller measures: sampled displacements, the AMB force, the rotor angle.

Conventions: positions in the fixed frame (m). The *key frame* is the
frame of the rotor's once-per-revolution mark, angle ``Omega t``; a
supervisor knows this angle but not where the unbalance sits on the rotor
(``phi_u``); its phases, as every phase, are measured from the mark. The
AMB force is what the controller computes from its coil currents with its
own magnet model (the linearised AMB: from its control law); the true
contact force is never measured.

>>> s = Sensors(noise_m=0.0)
>>> m = s.measure(0.0, 1e-4, 0.0, (10.0, 0.0), 1000.0)
>>> m.z, m.amb_force
((0.0001+0j), (10+0j))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..engine.validation import Validated, between, nonnegative, param, point, positive


@dataclass(frozen=True)
class Measurement:
    """One sample: time, measured displacement and AMB force (complex), rotor angle.

    ``coil_currents`` are the four magnets' currents (+x, -x, +y, -y; A)
    of the nonlinear AMB, None for the linearised one.
    """

    t: float
    z: complex
    amb_force: complex
    rotor_angle: float
    coil_currents: tuple[float, float, float, float] | None = None


@dataclass(frozen=True)
class Sensors(Validated):
    """Displacement sensors and the AMB force estimate, sampled at ``sample_rate_hz``."""

    section = "sensors"
    sample_rate_hz: float = param(5000.0, positive("Hz"), "supervisor sample rate", "Hz")
    noise_m: float = param(1e-6, nonnegative("m"), "displacement noise, rms per axis", "m")
    offset_m: tuple[float, float] = param((0.0, 0.0), point("m"),
                                          "displacement sensor offset (x, y)", "m")
    force_noise_n: float = param(0.0, nonnegative("N"), "AMB force estimate noise, rms per axis",
                                 "N")
    seed: int = param(0, between(0, 2**32 - 1), "seed of the noise", "")

    def __post_init__(self) -> None:
        super().__post_init__()
        # the generator is state, not a parameter: kept outside the dataclass fields
        object.__setattr__(self, "_rng", np.random.default_rng(int(self.seed)))

    @property
    def interval(self) -> float:
        """Sample interval (s)."""
        return 1.0 / self.sample_rate_hz

    def measure(self, t: float, x: float, y: float, amb_force: tuple[float, float],
                speed: float, coil_currents: tuple[float, ...] | None = None) -> Measurement:
        """A noisy sample of the true displacement ``(x, y)`` and AMB force at ``t``."""
        nx, ny, fx, fy = self._rng.standard_normal(4)  # type: ignore[attr-defined]
        z = complex(x + self.offset_m[0] + self.noise_m * nx,
                    y + self.offset_m[1] + self.noise_m * ny)
        force = complex(amb_force[0] + self.force_noise_n * fx,
                        amb_force[1] + self.force_noise_n * fy)
        currents = None if coil_currents is None else tuple(float(i) for i in coil_currents)
        return Measurement(t=t, z=z, amb_force=force, rotor_angle=speed * t,
                           coil_currents=currents)
