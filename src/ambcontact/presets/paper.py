"""The paper's data set and its cases (Figs 1, 3-8).

Data: m = 4.25 kg, wn = 638 rad/s, xi = 0.086, Omega = 1000 rad/s,
c_r = 0.4 mm, f_u = 425 N, kB = 6e7 N/m, cB = 2500 N s/m, mB = 0.18 kg,
mu = 0.05, R_B = 15 mm, 8-pole AMB with g0 = 0.8 mm under PID. The contact
stiffness (1e9 N/m, linear) is our choice; the paper gives none.

Phases are measured from the key mark, where the paper's unbalance sits
(``phi_u = 0``), so the control inputs' phases are also from the unbalance
force; the paper does not state its phase origin.

>>> paper("fig5").amb_force.amplitude
270.0
"""

from __future__ import annotations

from ..engine.model import (
    InitialState,
    LinearAMB,
    NonlinearAMB,
    Scenario,
    Solver,
    SynchronousAMBForce,
    System,
    TDBWhirl,
)
from ..errors import ParameterError
from ..machine.disk_scenario import disk_machine
from ..machine.machine import Machine
from ..machine.run import MachineRun

KICK = InitialState(rotor_velocity=(0.3, 0.0))
RAMP = {"ramp_start": 0.1, "ramp_time": 0.1}

PAPER_CASES = {
    "fig1": "linearised AMB, 0.3 m/s kick along +x into persistent forward rub (Sec. 2)",
    "fig3": "step of unbalance 425 N from rest at the centre, linearised AMB: contact-free whirl",
    "fig4": "nonlinear 8-pole AMB, 0.3 m/s kick along +x: persistent forward rub at C",
    "fig5": "fig4, then synchronous AMB force at 180 deg ramped 0 -> 270 N over 0.1 s",
    "fig6a": "fig4, then synchronous AMB force at +150 deg ramped 0 -> 340 N over 0.1 s",
    "fig6b": "fig4, then synchronous AMB force at -150 deg ramped 0 -> 425 N over 0.1 s",
    "fig7": "contact force of fig6b",
    "fig8": "fig4, then synchronous TDB whirl 0.1 mm at 90 deg ramped in over 0.1 s",
}


def _base(amb) -> Scenario:
    return Scenario(system=System(amb=amb), initial=KICK, solver=Solver(t_end=0.5))


def paper(case: str = "fig4") -> Scenario:
    """The scenario of one of the paper's figures (see ``PAPER_CASES``).

    Parameters
    ----------
    case : str
        ``"fig1"``, ``"fig3"``, ``"fig4"``, ``"fig5"``, ``"fig6a"``,
        ``"fig6b"``, ``"fig7"`` or ``"fig8"``.
    """
    if case not in PAPER_CASES:
        raise ParameterError("case", case, "one of " + ", ".join(PAPER_CASES))
    nonlinear = _base(NonlinearAMB())
    if case == "fig1":
        return _base(LinearAMB())
    if case == "fig3":
        return Scenario(system=System(amb=LinearAMB()), solver=Solver(t_end=0.2))
    if case == "fig4":
        return nonlinear
    if case == "fig5":
        return nonlinear.replace(amb_force=SynchronousAMBForce(270.0, 180.0, **RAMP))
    if case == "fig6a":
        return nonlinear.replace(amb_force=SynchronousAMBForce(340.0, 150.0, **RAMP))
    if case in ("fig6b", "fig7"):
        return nonlinear.replace(amb_force=SynchronousAMBForce(425.0, -150.0, **RAMP))
    return nonlinear.replace(tdb_whirl=TDBWhirl(0.1e-3, 90.0, **RAMP))


def paper_machine(case: str = "fig4") -> tuple[Machine, MachineRun]:
    """The scenario of one of the paper's figures as the one-disk machine it describes, and
    its run (:func:`ambcontact.machine.disk_scenario.disk_machine`).

    >>> machine, run = paper_machine("fig1")
    >>> machine.name, machine.ambs[0].model, run.initial.rotor_velocity
    ('paper-disk', 'linear', (0.3, 0.0))
    """
    return disk_machine(paper(case))
