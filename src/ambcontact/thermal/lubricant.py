r"""A lubricant's kinematic viscosity at its temperature: the Walther equation of ASTM D341.

ASTM D341 (Standard Practice for Viscosity-Temperature Equations and Charts
for Liquid Petroleum or Hydrocarbon Products) relates a mineral oil's
kinematic viscosity ``nu`` (mm^2/s) to its absolute temperature ``T`` (K)
by Walther's equation

.. math:: \log_{10}\log_{10}(\nu + 0.7) = A - B \log_{10} T,

a straight line on its chart, fixed by two points: the viscosities at
40 C and 100 C that an oil's data sheet gives (ISO 3448 grades are named
by the first). The ``0.7`` holds above 2 mm^2/s, as the standard says
(its smaller corrections below are left out). SI at the interface (m^2/s,
K).

Examples
--------
An ISO VG 32 oil of viscosity index about 100 (32 and 5.4 mm^2/s):

>>> oil = WaltherOil(32e-6, 5.4e-6)
>>> round(oil.viscosity(313.15) * 1e6, 6), round(oil.viscosity(373.15) * 1e6, 6)
(32.0, 5.4)
>>> round(oil.viscosity(343.15) * 1e6, 1)        # at 70 C, mm^2/s
11.2
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ParameterError

#: The two temperatures an oil's data sheet gives its viscosity at (K): 40 C and 100 C.
T_40, T_100 = 313.15, 373.15


def _loglog(nu_mm2_s: float) -> float:
    return math.log10(math.log10(nu_mm2_s + 0.7))


@dataclass(frozen=True)
class WaltherOil:
    """An oil by its kinematic viscosities at 40 C and 100 C (m^2/s)."""

    viscosity_40: float
    viscosity_100: float

    def __post_init__(self) -> None:
        if not 2e-6 < self.viscosity_100 < self.viscosity_40:
            raise ParameterError("viscosity_100", self.viscosity_100,
                                 "above 2e-6 m^2/s and below the viscosity at 40 C, "
                                 f"{self.viscosity_40} m^2/s")

    @property
    def slope(self) -> float:
        """Walther's ``B``."""
        return ((_loglog(self.viscosity_40 * 1e6) - _loglog(self.viscosity_100 * 1e6))
                / (math.log10(T_100) - math.log10(T_40)))

    def viscosity(self, temperature: float) -> float:
        """The kinematic viscosity at ``temperature`` (K), m^2/s."""
        if not temperature > 0.0:
            raise ParameterError("temperature", temperature, "above 0 K")
        a = _loglog(self.viscosity_40 * 1e6) + self.slope * math.log10(T_40)
        return (10.0 ** (10.0 ** (a - self.slope * math.log10(temperature))) - 0.7) * 1e-6
