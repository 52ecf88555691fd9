"""
Closed-form theory and region maps
==================================

:mod:`ambcontact.theory` gives the paper's Section 3 and 4 in closed form:
the contact-free orbit (Eq. 4), every steady forward rub (Eqs 5-10) with
its stability, the unbalance limits between which contact-free whirl and
rub coexist, and the smallest synchronous AMB force or TDB whirl that
leaves no steady rub. :mod:`ambcontact.theory.maps` evaluates the same over
grids, and :mod:`ambcontact.report.theory_maps` draws the maps.

The AMB is the linearised one (``wn``, ``xi``); a nonlinear AMB is
represented by its linearisation at the centre. Two forms of the rub
condition: ``"paper"`` (rigid TDB, rigid contact, the paper's Eqs 5-10) and
``"hardware"`` (the resiliently mounted TDB and the linear contact
stiffness). Conventions: ``w = z exp(-i Omega t)``, the key mark's frame,
angles are ``arg(w)`` in (-180, 180], and every phase is measured from the
key mark (the paper's unbalance sits at phase 0).
"""

# %%
# The contact-free orbit
# ----------------------
# Eq. (4): in the rotating frame the contact-free synchronous whirl is the
# constant ``w_E = f_u / D`` with ``D`` the AMB's dynamic stiffness.

import cmath
import math

from ambcontact import LinearAMB, System, theory

machine = System(amb=LinearAMB())  # the paper's data set, linearised AMB
w_e = theory.contact_free_orbit(machine)
print(f"|w_E| = {abs(w_e) * 1e3:.4f} mm at arg(w) = {math.degrees(cmath.phase(w_e)):.1f} deg; "
      f"clearance {machine.tdb.clearance * 1e3} mm")

# %%
# Rub branches
# ------------
# :func:`~ambcontact.theory.rub.rub_branches` returns every steady forward
# rub, largest contact force first: force, the paper's rub angle ``psi``
# (``w_C = c_r exp(-i psi)``), our angle ``arg(w)`` and whether the branch
# is an attractor. At 425 N there are two: a stable rub and a saddle.

for form in theory.FORMS:
    print(f"{form} form:")
    for b in theory.rub_branches(machine, form):
        print(f"  f_c = {b.contact_force:7.1f} N, psi = {b.psi_deg:6.1f} deg, "
              f"arg(w) = {b.angle_deg:6.1f} deg, stable: {b.stable}")

# %%
# Where rub and contact-free whirl coexist
# ----------------------------------------
# A rub exists above :func:`~ambcontact.theory.rub.rub_min_unbalance`; the
# contact-free orbit fits in the clearance below
# :func:`~ambcontact.theory.rub.contact_free_max_unbalance`. In between
# (425 N lies there) the machine is bi-stable: a kick decides.

print(f"a rub exists from f_u = {theory.rub_min_unbalance(machine):.1f} N")
print(f"the contact-free orbit fits up to f_u = {theory.contact_free_max_unbalance(machine):.1f} N")

# %%
# Recovery thresholds
# -------------------
# The smallest synchronous AMB force at a phase (from the key mark)
# that leaves no steady rub; ``None`` where no amplitude works. And the
# window of phases in which a 0.1 mm TDB whirl does the same.

for phase in (180.0, 150.0, -150.0, 90.0):
    f = theory.amb_recovery_min_force(machine, phase)
    print(f"AMB force at {phase:6.1f} deg: " + ("none recovers" if f is None else f"{f:.1f} N"))
print("TDB whirl 0.1 mm recovers for phases (from, to, counter-clockwise):",
      [[round(a, 1), round(b, 1)] for a, b in theory.tdb_recovery_phase_window(machine, 0.1e-3)])
print(f"best TDB whirl phase: {theory.tdb_best_phase_deg(machine):.1f} deg")

# %%
# All of it at once, as ``ambcontact theory --json`` prints it:

import json

summary = theory.summary(machine)
print(sorted(summary))
print(json.dumps(summary["amb_recovery_min_force_N"]), "(N, by phase from the key mark)")

# %%
# Region maps
# -----------
# :func:`~ambcontact.theory.maps.bistability_map` labels every (speed,
# unbalance) point with a region code (``theory.REGIONS``);
# :func:`~ambcontact.theory.maps.amb_recovery_map` and
# :func:`~ambcontact.theory.maps.tdb_recovery_map` mark the inputs that leave
# no rub. All three are :class:`xarray.Dataset` objects.

import numpy as np

from ambcontact.report import theory_maps

for code, meaning in theory.REGIONS.items():
    print(code, meaning)

speeds = np.linspace(300.0, 2500.0, 45)
unbalances = np.linspace(20.0, 1500.0, 45)
regions = theory.bistability_map(machine, speeds, unbalances)
print(regions)

fig_regions = theory_maps.bistability_figure(
    regions, marker=(machine.rotor.speed, machine.rotor.unbalance_force))

# %%
# The AMB force that recovers the rotor: a disc in the force plane centred
# on ``-f_u``, seen here over amplitude and phase (0 to 360 deg, so that the
# region round 180 deg, opposite the unbalance, is in one piece).

phases = np.arange(0.0, 360.0, 4.0)
amb_map = theory.amb_recovery_map(machine, np.linspace(0.0, 850.0, 60), phases)
fig_amb = theory_maps.recovery_figure(amb_map)

# %%
# The same for a synchronous TDB whirl, in the hardware form (resilient TDB).

tdb_map = theory.tdb_recovery_map(machine, np.linspace(0.0, 0.3e-3, 60), phases,
                                  form="hardware")
fig_tdb = theory_maps.recovery_figure(tdb_map)
