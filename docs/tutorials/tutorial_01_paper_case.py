"""
Simulate and plot a paper case
==============================

The paper's Fig. 4: the rotor, levitated by the nonlinear 8-pole AMB and
whirling with its 425 N unbalance, is kicked at 0.3 m/s along +x, touches
its touchdown bearing and stays in a persistent forward rub. Fig. 5 then
ramps in a synchronous AMB force that frees it. This tutorial runs both
cases, looks at the motion in the fixed and in the rotating frame, and at
the contact force.

Conventions: positions are complex, ``z = x + i y``, in the fixed frame
(m); the synchronously rotating frame is the key mark's,
``w = z exp(-i Omega t)``, in which the paper's unbalance force (at phase
0) points along +u and a steady forward whirl is a fixed point; every phase
is measured from the key mark.
"""

# %%
# The paper's cases
# -----------------
# :func:`ambcontact.presets.paper` returns the
# :class:`~ambcontact.engine.model.Scenario` of a figure: machine, initial
# state, inputs and solver settings, all frozen and validated.

from ambcontact import analysis, plotting, presets, simulate
from ambcontact.presets import PAPER_CASES

for name, text in PAPER_CASES.items():
    print(f"{name:6s} {text}")

case = presets.paper("fig4")
rotor = case.system.rotor
print(f"Omega = {rotor.speed} rad/s, f_u = {rotor.unbalance_force} N, "
      f"clearance c_r = {case.system.tdb.clearance * 1e3} mm, t_end = {case.solver.t_end} s")

# %%
# Simulate
# --------
# :func:`ambcontact.simulate <ambcontact.machine.scenario_run.simulate>`
# integrates the scenario with the compiled DOP853 engine (contact onsets
# and losses located as events) and returns a
# :class:`~ambcontact.engine.result.Result`: time histories in the fixed
# frame, the contact episodes and the solver statistics.

result = simulate(case)
print(result.status, "| in contact at the end:", result.in_contact_at_end)
print(f"{len(result.episodes)} contact episode(s); the first starts at "
      f"{result.episodes[0].start * 1e3:.2f} ms")
print(f"{result.stats.steps} integrator steps, {result.stats.rejected_steps} rejected")

# %%
# The steady numbers of the run (the same as ``ambcontact simulate --json``):
# the mean contact force over the last ten revolutions and where the rotor
# sits in the rotating frame.

s = analysis.summary(result)
print(f"mean contact force, last 10 revolutions: {s['mean_contact_force_last_10_revs_N']:.0f} N")
w = s["rotating_frame_mean_last_10_revs"]
print(f"rotating frame: |w| = {w['radius_mm']:.3f} mm at arg(w) = {w['angle_deg']:.1f} deg")

# %%
# The rotating frame
# ------------------
# ``Result.rotating_position`` is ``w = z exp(-i Omega t)``. In
# it the steady rub is (nearly) a point on the clearance circle; the
# nonlinear AMB leaves a small orbit round it.

import numpy as np

w_by_hand = result.rotor_position * np.exp(-1j * rotor.speed * result.t)
print("same as Result.rotating_position:", np.allclose(w_by_hand, result.rotating_position))

# %%
# Plot the orbits
# ---------------
# :func:`ambcontact.plotting.orbits <ambcontact.report.figures.orbits>`
# (``ambcontact.plotting`` is :mod:`ambcontact.report.figures`) draws the
# fixed-frame orbit beside the rotating-frame one, with the clearance
# circle. It returns a matplotlib ``Figure`` (built without pyplot); save it
# with :func:`ambcontact.plotting.save <ambcontact.report.figures.save>`.

fig_orbits = plotting.orbits(result)

# %%
# The contact force against time: a few impacts after the kick, then the
# rotor stays on the TDB.

fig_force = plotting.contact_force_figure(result)

# %%
# Recovery by a synchronous AMB force (Fig. 5)
# --------------------------------------------
# Fig. 5 starts as Fig. 4 and ramps a synchronous AMB force at 180 deg from
# the unbalance force up to 270 N over 0.1 s from t = 0.1 s.

fig5 = presets.paper("fig5")
print(fig5.amb_force)
recovered = simulate(fig5)
print("in contact at the end:", recovered.in_contact_at_end)
print(f"contact lost for good at {analysis.last_contact_end(recovered):.3f} s, "
      f"with {analysis.amb_force_at_last_loss(recovered):.0f} N of AMB force applied")

# %%
# Both runs in one rotating-frame plot: the rub at C, and the orbit that
# leaves the clearance circle once the force is strong enough.

fig_overlay = plotting.rotating_overlay([result, recovered],
                                        ["Fig. 4: persistent rub", "Fig. 5: 270 N at 180 deg"])
