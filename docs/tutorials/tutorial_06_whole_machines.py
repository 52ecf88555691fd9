"""
Whole machines: two planes, rub theory and transients
=====================================================

:mod:`ambcontact.machine` holds whole machines: a rotor (a rigid disk, or a
rigid body that translates and tilts with gyroscopic coupling) with AMB,
TDB and unbalance stations at axial positions. The same compiled
integrator as the paper's disk runs their transients, locating contact
onset and loss at every TDB plane.

Conventions (``docs/design.md#whole-machines``): axial positions from the
rotor's left end; the spin is positive from ``x`` towards ``y``; on
machines the rotating frame is the key mark's, ``w = z exp(-i Omega t)``,
and every phase (unbalances, AMB force, TDB whirl) is measured from it.
"""

# %%
# The shipped two-plane machine
# -----------------------------
# A 37 kg steel cylinder on two AMBs with non-collocated sensors, a TDB
# outboard of each. Its closed-loop modes at the running speed:

from ambcontact.engine.model import Solver
from ambcontact.machine import (
    MachineInitial,
    MachineRun,
    Unbalance,
    modes,
    simulate_machine,
)
from ambcontact.presets import machine as shipped
from ambcontact.report.machine_figures import tdb_planes
from ambcontact.theory import (
    branch_contacts,
    machine_rub_branches,
    machine_rub_pairs,
    steady_rub,
)

machine = shipped("rigid-body")
found = modes(machine)
for w, z, whirl in zip(found.natural_frequencies_rad_s, found.damping_ratios, found.whirl,
                       strict=True):
    print(f"{w:7.1f} rad/s, damping ratio {z:.3f}, {whirl}")

# %%
# A kick into both TDBs
# ---------------------
# 0.3 m/s along +x at the centre of mass: the rotor strikes both TDBs,
# bounces, and settles back into its contact-free orbit. Each plane has its
# own episodes; the figure puts the planes side by side (the key-mark-frame
# orbit at the plane with its clearance circle, over the contact force).

run = MachineRun(solver=Solver(t_end=0.08), initial=MachineInitial(rotor_velocity=(0.3, 0.0)))
kicked = simulate_machine(machine, run)
for trace in kicked.tdbs:
    peak = max(e.peak_force for e in trace.episodes)
    print(f"{trace.name}: {len(trace.episodes)} contact episodes, peak {peak:.0f} N")
tdb_planes(kicked)

# %%
# A rub at one plane: theory against the transient
# ------------------------------------------------
# A large unbalance near the left end. The receptance theory gives the
# steady rub at ``nde-tdb`` with the other plane free: in the paper form
# (rigid ring, rigid contact) and in the hardware form (each TDB's ring on
# its mount and its contact compliance). The transient, run from rest,
# settles on the hardware form's force; the paper form is 19 % lower.

rubbing = machine.replace(
    ambs=tuple(a.replace(current_limit=1e3) for a in machine.ambs),  # amplifiers that don't clip
    tdbs=tuple(t.replace(contact_damping=2e4) for t in machine.tdbs),
    unbalances=(Unbalance(position=0.05, magnitude=3e-3),))
(paper,) = machine_rub_branches(rubbing, "nde-tdb")
(hardware,) = machine_rub_branches(rubbing, "nde-tdb", form="hardware")
settled = simulate_machine(rubbing, MachineRun(solver=Solver(t_end=0.3)))
nde = settled.tdb("nde-tdb")
simulated = nde.normal_force[settled.last_revolutions(10)].mean()
print(f"paper form {paper.contact_force:.1f} N, hardware form {hardware.contact_force:.1f} N, "
      f"simulated {simulated:.1f} N (in contact at the end: {nde.in_contact_at_end})")
tdb_planes(settled)

# %%
# Its stability
# -------------
# :func:`~ambcontact.theory.machine_rub_stability.steady_rub` finds the
# transient model's own fixed point near the branch in the rotating frame
# and the eigenvalues of its Jacobian there.

rub = steady_rub(rubbing, branch_contacts(["nde-tdb"], [hardware.contact_force],
                                          [hardware.normal], [0.1]))
print(f"fixed point {rub.contact_forces['nde-tdb']:.1f} N, stable: {rub.stable}, "
      f"leading eigenvalue {rub.eigenvalues[0]:.3f} 1/s")

# %%
# Two planes at once
# ------------------
# With both ends unbalanced enough, the rotor rubs at both TDBs. Every such
# branch is found numerically (a scan of both contact angles, polished by
# Newton).

both = rubbing.replace(unbalances=(Unbalance(position=0.1, magnitude=6e-3),
                                   Unbalance(position=0.5, magnitude=4e-3, phase_deg=60.0)))
for pair in machine_rub_pairs(both, form="hardware"):
    forces = ", ".join(f"{n} {f:.0f} N" for n, f in zip(pair.tdbs, pair.contact_forces,
                                                        strict=True))
    rub = steady_rub(both, branch_contacts(pair.tdbs, pair.contact_forces, pair.normals,
                                           [0.1, 0.1]))
    print(f"{forces}; stable: {rub.stable}")
