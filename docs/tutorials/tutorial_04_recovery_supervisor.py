"""
The recovery supervisor in closed loop
======================================

:mod:`ambcontact.control` runs a supervisor inside the simulation at its
own sample rate (default 5 kHz; commands held between samples, the
synchronous waveform turning with the rotor). It sees only what an AMB
controller sees: noisy sampled displacements, its own AMB force and the
rotor's key-mark angle ``Omega t``. It never reads the contact force and
does not know where the unbalance sits on the rotor; **its phases are
measured from the key mark**, as every phase in ambcontact.

The supervisor detects persistent contact, estimates the unbalance from the
rub (Newton's law for the synchronous components), ramps a recovery action
in at the paper's rate, holds it until contact loss has been seen for a few
revolutions, ramps it out and hands back to normal levitation.
"""

# %%
# A rub to recover from
# ---------------------
# The Fig. 4 case: nonlinear 8-pole AMB, a 0.3 m/s kick into persistent
# forward rub. The scenario carries no AMB force or TDB whirl of its own:
# the supervisor commands them.

from ambcontact import presets
from ambcontact.control import amb_phase_choosing, open_loop_baseline, simulate_supervised

scenario = presets.paper("fig4").with_solver(t_end=0.6)
policy = amb_phase_choosing()
print(policy)

# %%
# Simulate with the supervisor in the loop
# ----------------------------------------
# :func:`~ambcontact.control.closed_loop.simulate_supervised` returns a
# :class:`~ambcontact.control.closed_loop.SupervisedRun`: the motion
# (``result``), the supervisor's per-sample ``timeline``, its ``events``
# and a ``summary``.

run = simulate_supervised(scenario, policy)
for t, text in run.events:
    print(f"{t * 1e3:7.1f} ms  {text}")

# %%
# The numbers (times in s, forces in N):

for key in ("rubbed", "detection_delay_s", "action_start_s", "time_to_recover_s",
            "peak_contact_force_during_recovery_N", "handback_s", "recovered",
            "recontacts_after_handback"):
    value = run.summary[key]
    print(f"{key:40s} {value:.4g}" if isinstance(value, float) else f"{key:40s} {value}")

# %%
# The timeline
# ------------
# :func:`ambcontact.report.control_figures.timeline_figure`: the true
# contact force with the supervisor's estimate of it, the detector state and
# the supervisor mode, and the commanded AMB force with its phase from the
# key mark.

from ambcontact.report import control_figures

fig_timeline = control_figures.timeline_figure(run)

# %%
# The per-sample timeline is an :class:`xarray.Dataset`:

print(run.timeline)

# %%
# When the unbalance is not at the key mark
# -----------------------------------------
# The paper's open-loop ramp is a fixed phase, 180 deg from the key mark:
# opposite the unbalance only when the unbalance sits at the mark
# (``phi_u = 0``). Turn the unbalance (and the kick with it) by 90 deg on
# the rotor: the estimating policy finds the unbalance at about 90 deg in
# the key frame and pushes at about -90 deg; the fixed-phase baseline
# pushes at 180 deg, sideways to the unbalance, reaches its limit still in
# contact and gives up.

from ambcontact import InitialState

turned = scenario.replace(
    system=scenario.system.replace(rotor=scenario.system.rotor.replace(unbalance_phase_deg=90.0)),
    initial=InitialState(rotor_velocity=(0.0, 0.3)))
for name, p in (("estimating", amb_phase_choosing()), ("baseline", open_loop_baseline())):
    r = simulate_supervised(turned, p)
    print(f"{name:10s} recovered: {r.summary['recovered']!s:5s}  "
          f"gave up: {r.summary['gave_up']!s:5s}  "
          f"events: {'; '.join(text for _, text in r.events[:2])}")
