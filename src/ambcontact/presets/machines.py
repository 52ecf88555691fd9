"""Shipped whole machines (``ambcontact preset --list``).

``rigid-body``: a two-plane machine with realistic values, chosen here
(no single published rig):

- rotor: a solid steel cylinder, 0.1 m across and 0.6 m long (density
  7850 kg/m^3): 37.0 kg, transverse inertia ``m (3 r^2 + L^2) / 12`` =
  1.133 kg m^2 about its centre, polar ``m r^2 / 2`` = 0.0462 kg m^2;
- AMBs 0.2 m either side of the centre (``nde`` at 0.1 m, ``de`` at
  0.5 m), sensors 30 mm outboard of them; air gap 0.5 mm, force-current
  factor 200 N/A and negative stiffness 1e6 N/m (a bias of 2.5 A:
  ``k_s / k_i = i_0 / g_0``), control current limit 2.5 A (500 N a axis,
  against a 181 N share of the weight);
- PID per bearing placed, on half the rotor's mass, at the poles of
  ``(s^2 + 2 xi wn s + wn^2)(s + p)`` with ``wn`` = 300 rad/s, ``xi`` = 0.15,
  ``p`` = 0.05 ``wn`` (as :meth:`ambcontact.engine.model.NonlinearAMB.gains`
  does for the disk), derivative filter 50 us;
- TDBs 60 mm outboard of the AMBs (0.04 and 0.56 m), clearance 0.25 mm
  (half the air gap), ring 0.4 kg on a 5e7 N/m, 2e3 N s/m mount, contact
  1e9 N/m, friction 0.1;
- unbalance of balance grade G 2.5 at the running speed (ISO 21940-11:
  ``e = 2.5 mm/s / Omega``), split between two planes 0.15 m from the
  centre at 0 and 90 deg (a dynamic unbalance);
- running speed 1000 rad/s (9550 rpm), range up to 1500 rad/s.

``rigid-body-ball``: the same machine on rolling-element TDBs, for drops
(``ambcontact drop``), values of the size class chosen here, not a
catalogue's: a 6010-size deep-groove ball bearing at each TDB plane (50 mm
bore, 80 mm outside, 16 mm wide), the journal 0.25 mm under the bore
(radial clearance 0.25 mm as before); 14 balls of 5/16 in (7.94 mm) on a
65 mm pitch circle, no internal clearance, steel (Hertz contacts of
:mod:`ambcontact.machine.ball_bearing`, grooves at 0.52 and 0.53 of the
ball); inner race 85 g (a steel ring 50-58 mm across, 16 mm wide), polar
inertia ``m (r_o^2 + r_i^2) / 2`` = 6.2e-5 kg m^2; drag 0.02 N m
(Coulomb) plus 1e-5 N m s/rad; journal on race Hertz ``4e11 N/m^1.5``
(a fit of the conformal line contact of the journal in the bore over the
16 mm width: about 3 um at 2 kN), friction 0.1 smoothed below a slip of
1e-2 m/s (a convergence study, ``tests/validation/test_drop_regularisation.py``: 1e-2
to 1e-4 m/s give the same heat to 1e-5 and the same race spin-up, at up to
15 times fewer steps). Damping (``docs/design.md#rolling-element-tdb``): a
coefficient of restitution of 0.8 for the rotor's impact at the free-fall
speed ``sqrt(2 g c)`` = 0.070 m/s (a value chosen here, the one the preset
had for the contact), which sets a Hunt-Crossley damping of each ball's
contacts (:mod:`ambcontact.machine.impact`: 7.95 s/m at the planes'
effective mass of 11.5 kg); the journal's contact and the outer ring's seat
undamped (no damper beside the ball set). Its
ratings from that geometry (ISO 76 and ISO 281,
:mod:`ambcontact.machine.ball_bearing`): C0r 13.8 kN, Cr 18.1 kN. For
coast-downs (``docs/design.md#coast-downs``) its thermal data are the TDB
fields' defaults, those of the same 6010 size: races 16 mm wide, the outer
race 80 mm outside (the outer raceway plus 0.45 of a ball), a steel
housing ring 120 mm outside and 32 mm long seated at 1e4 W/(m^2 K), a solid
journal; in air at 293.15 K with 10 W/(m^2 K) of free convection (the
run's ``[thermal]`` defaults).

``flywheel-ball``: a vacuum flywheel-like machine on ``rigid-body-ball``'s
6010-size ball TDBs, for coast-downs (``ambcontact coastdown --preset
flywheel-ball``), values chosen here, not a published machine's: a solid
steel cylinder 0.16 m across and 0.5 m long (78.9 kg, polar inertia 0.252
kg m^2, transverse 1.78 kg m^2), horizontal, running at 3000 rad/s (28,650
rpm, 1.13 MJ of spin energy; a rim speed of 240 m/s), range up to 3300
rad/s; AMBs at 0.1 and 0.4 m with ``rigid-body``'s air gap and filter but
twice its magnets (2e6 N/m, 400 N/A) and a 3 A current limit (1200 N a
axis, against a 387 N share of the weight), PID placed as
``rigid-body``'s on half the rotor's mass; TDBs at 0.04 and 0.46 m; a G 1
unbalance (``e = 1 mm/s / Omega``) in two planes at 0 and 90 deg. Its run
(:func:`machine_run`) is in vacuum: ``[thermal] vacuum = true``, the
TDBs losing their heat by radiation only, no windage (the spin's drag 0).

``flexible``: a machine whose first bending mode lies in its speed range,
values chosen here: a solid steel shaft 1.0 m long and 50 mm across, ten
Timoshenko elements (:class:`~ambcontact.machine.ShaftRotor`, ROSS's steel),
a steel disk 200 mm across and 40 mm wide on a 50 mm bore at midspan (9.2
kg; 24.5 kg in all), structural damping ``1e-5 K``; AMBs at 0.1 and 0.9 m
(collocated sensors) with the magnets, limits and PID placement of
``rigid-body`` on half the rotor's mass; resilient TDBs at both ends as
``rigid-body``'s; a G 2.5 unbalance at the disk. Running speed 600 rad/s,
range up to 2000 rad/s; the first bending pair near 1250 rad/s (damping
ratio about 0.12 from the AMBs).

``flexible-ball``: ``flexible`` on the ball-bearing TDBs of
``rigid-body-ball`` (a 6010-size bearing at each shaft end, whose 50 mm bore
takes the 50 mm shaft with the same 0.25 mm radial clearance), for drops of
a flexible rotor (``ambcontact drop --preset flexible-ball``; reduce it with
a ``[reduction]`` table to run it fast). Its restitution of 0.8 gives 8.76 s/m
each ball: the shaft's effective mass at its end planes is 0.25 kg, which
bears on the damping only through the weight's share of the impact.

``ross-rig``: the magnetic bearing test rig that ROSS ships as
``ross.rotor_amb_example()`` (ROSS 2.3; the rig of the Universidade
Federal de Uberlandia, doi:10.14393/ufu.di.2015.186), no ROSS needed:

- rotor: ROSS's shaft and disks as data (:mod:`ambcontact.presets.ross_rig`:
  53 nodes, 52 Timoshenko elements of 6.35 to 54 mm, steel of 1.9e11 Pa and
  7850 kg/m^3, 19 disks), 0.646 m long, 5.925 kg, centre of mass at 0.3376
  m; ROSS's structural damping ``2.5 M`` (1/s), here on the whole mass
  matrix;
- AMBs ``amb12`` and ``amb43`` at ROSS's nodes 12 and 43 (0.153 and
  0.5669 m), collocated sensors (as ROSS), ROSS's magnets: air gap 1 mm,
  ``k_s`` = 4645 N/m and ``k_i`` = 4.645 N/A (``MagneticBearingElement``: 200
  turns, 1 cm^2 poles at 0.392 rad, bias 1 A; Schweitzer and Maslen
  p. 343), pole angle 22.46 deg;
- PID not ROSS's: its ``K_p`` 1000, ``K_d`` 5 A/m (``k_amp = k_sense = 1``) give
  ``k_i K_p - k_s`` = 0 N/m, no levitation; here placed as for
  ``rigid-body``, on half the rotor's mass, at ``(s^2 + 2 xi wn s +
  wn^2)(s + p)`` with ``wn`` = 200 rad/s, ``xi`` = 0.2, ``p`` = 0.05 ``wn``
  (``K_p`` 27020 A/m, ``K_I`` 2.551e5 A/(m s), ``K_D`` 57.4 A s/m), with
  ROSS's derivative filter (``n_f`` = 1e4 rad/s: 100 us). Closed loop at
  standstill: the rigid-body modes at 195 rad/s (damping ratio 0.19) and
  238 rad/s (0.244), the first bending pair at 667 rad/s (0.036); stable
  from 0 to 1200 rad/s, the slowest decay 0.040 1/s (ROSS's structural
  damping on the shaft elements only);
- control current limit 10 A. ROSS's magnets are weak: at their 1 A bias
  a 1 A control current pulls ``k_i i`` = 4.6 N, against a share of the
  weight of 32.2 N at ``amb12`` and 25.9 N at ``amb43`` (58.1 N in all);
  carrying it takes 6.93 A and 5.58 A of control current, 69 % and 56 %
  of the limit (46.5 N a bearing). This is the linear AMB model (``model =
  "linear"``); a real rig of these magnets would need a larger bias, and
  the 8-pole model at this bias could not carry the weight;
- TDBs ``tdb15`` and ``tdb41`` at nodes 15 and 41 (0.1804 and 0.5457 m),
  on the 49.9 mm collars next to the bearings' rotor stacks (27.4 mm
  inboard of ``amb12``, 21.2 mm of ``amb43``; journal radius 24.95 mm),
  clearance 0.5 mm (half the air gap); a 0.1 kg ring (a steel bushing 62
  mm outside and 12 mm wide) on a 1.25e7 N/m, 500 N s/m mount (the
  ring's frequency and damping ratio as ``rigid-body``'s, 11.2e3 rad/s
  and 0.22), contact 2e8 N/m (``rigid-body``'s 1e9 N/m scaled with the
  rotor's mass and rounded), friction 0.1;
- unbalance of balance grade G 2.5 at the running speed at the midspan
  disk (node 28, 0.364 m): 3.70e-5 kg m;
- running speed 400 rad/s (3820 rpm), range up to 1200 rad/s (the speed
  of ROSS's own AMB time-response test, ``test_amb_controller``), which
  crosses the first forward bending critical speed near 675 rad/s.
"""

from __future__ import annotations

import math

from ..errors import ParameterError
from ..machine import (
    AMBStation,
    Machine,
    MachineRun,
    RigidBodyRotor,
    ShaftDisk,
    ShaftRotor,
    TDBStation,
    Thermal,
    Unbalance,
)
from .ross_rig import AMB_NODES, ross_rig_rotor

STEEL_DENSITY = 7850.0  # kg/m^3


def cylinder(diameter: float, length: float, density: float = STEEL_DENSITY) -> RigidBodyRotor:
    """A solid cylinder as a rigid body, its centre of mass at mid-length.

    >>> round(cylinder(0.1, 0.6).mass, 2)
    36.99
    """
    r = diameter / 2.0
    m = density * math.pi * r * r * length
    return RigidBodyRotor(mass=m, transverse_inertia=m * (3 * r * r + length**2) / 12.0,
                          polar_inertia=m * r * r / 2.0, length=length,
                          centre_of_mass=length / 2.0)


def placed_pid(mass: float, force_displacement: float, force_current: float, wn: float,
               xi: float, pole_ratio: float) -> dict[str, float]:
    """PID gains that place a bearing carrying ``mass`` at ``(s^2 + 2 xi wn s + wn^2)(s + p)``.

    >>> g = placed_pid(18.5, 1e6, 200.0, 300.0, 0.15, 0.05)
    >>> round(g["proportional_gain"])
    13450
    """
    p = pole_ratio * wn
    return {"proportional_gain": (mass * (wn**2 + 2 * xi * wn * p) + force_displacement)
            / force_current,
            "integral_gain": mass * wn**2 * p / force_current,
            "derivative_gain": mass * (2 * xi * wn + p) / force_current}


def _two_plane_ambs(mass: float, positions: tuple[float, float], force_displacement: float,
                    force_current: float, current_limit: float) -> tuple[AMBStation, ...]:
    """``nde`` and ``de`` AMBs with sensors 30 mm outboard, a 0.5 mm air gap and a 50 us
    derivative filter, their PID placed on half of ``mass`` at ``wn`` = 300 rad/s, ``xi`` =
    0.15, ``p`` = 0.05 ``wn`` (:func:`placed_pid`)."""
    magnet = {"air_gap": 0.5e-3, "force_displacement": force_displacement,
              "force_current": force_current, "derivative_filter_time": 50e-6,
              "current_limit": current_limit}
    gains = placed_pid(mass / 2.0, force_displacement, force_current, 300.0, 0.15, 0.05)
    return (AMBStation(name="nde", position=positions[0], sensor_offset=-0.03, **magnet,
                       **gains),
            AMBStation(name="de", position=positions[1], sensor_offset=0.03, **magnet,
                       **gains))


def rigid_body() -> Machine:
    """The two-plane rigid-body machine (values in the module docstring)."""
    rotor = cylinder(0.1, 0.6)
    speed = 1000.0
    ambs = _two_plane_ambs(rotor.mass, (0.1, 0.5), 1.0e6, 200.0, 2.5)
    ring = {"clearance": 0.25e-3, "ring_mass": 0.4, "mount_stiffness": 5e7,
            "mount_damping": 2e3, "contact_stiffness": 1e9, "friction_coefficient": 0.1}
    tdbs = (TDBStation(name="nde-tdb", position=0.04, **ring),
            TDBStation(name="de-tdb", position=0.56, **ring))
    u = rotor.mass * 2.5e-3 / speed / 2.0          # kg m a plane, G 2.5
    unbalances = (Unbalance(position=0.15, magnitude=u, phase_deg=0.0),
                  Unbalance(position=0.45, magnitude=u, phase_deg=90.0))
    return Machine(name="rigid-body", rotor=rotor, ambs=ambs, tdbs=tdbs,
                   unbalances=unbalances, speed=speed, max_speed=1500.0)


def rigid_body_ball() -> Machine:
    """The two-plane machine on ball-bearing TDBs (values in the module docstring)."""
    base = rigid_body()
    ball = {"kind": "ball", "ring_mass": 0.085, "race_inertia": 6.2e-5,
            "race_viscous_drag": 1e-5, "race_coulomb_drag": 0.02, "balls": 14,
            "ball_diameter": 7.9375e-3, "pitch_diameter": 0.065, "bearing_clearance": 0.0,
            "contact_law": "hertz", "contact_stiffness": 4e11, "contact_damping": 0.0,
            "restitution": 0.8, "impact_speed": 0.0, "mount_damping": 0.0,
            "slip_regularisation": 1e-2}
    return base.replace(name="rigid-body-ball",
                        tdbs=tuple(t.replace(**ball) for t in base.tdbs))


def flexible() -> Machine:
    """A flexible machine whose first bending mode lies in its speed range (module docstring)."""
    disk = ShaftDisk.from_geometry(node=5, width=0.04, outer_diameter=0.2, inner_diameter=0.05)
    rotor = ShaftRotor.uniform(length=1.0, outer_diameter=0.05, elements=10, disks=(disk,),
                               damping_beta=1e-5)
    speed = 600.0
    magnet = {"air_gap": 0.5e-3, "force_displacement": 1.0e6, "force_current": 200.0,
              "derivative_filter_time": 50e-6, "current_limit": 2.5}
    gains = placed_pid(rotor.mass / 2.0, 1.0e6, 200.0, 300.0, 0.15, 0.05)
    ambs = (AMBStation(name="nde", position=0.1, **magnet, **gains),
            AMBStation(name="de", position=0.9, **magnet, **gains))
    ring = {"clearance": 0.25e-3, "ring_mass": 0.4, "mount_stiffness": 5e7,
            "mount_damping": 2e3, "contact_stiffness": 1e9, "friction_coefficient": 0.1}
    tdbs = (TDBStation(name="nde-tdb", position=0.0, **ring),
            TDBStation(name="de-tdb", position=1.0, **ring))
    u = rotor.mass * 2.5e-3 / speed                 # kg m, G 2.5, at the disk
    return Machine(name="flexible", rotor=rotor, ambs=ambs, tdbs=tdbs,
                   unbalances=(Unbalance(position=0.5, magnitude=u, phase_deg=0.0),),
                   speed=speed, max_speed=2000.0)


def flexible_ball() -> Machine:
    """The flexible machine on ``rigid-body-ball``'s ball-bearing TDBs (module docstring)."""
    base = flexible()
    ball = {k: getattr(rigid_body_ball().tdbs[0], k) for k in _BALL_TDB_FIELDS}
    return base.replace(name="flexible-ball", tdbs=tuple(t.replace(**ball) for t in base.tdbs))


#: The fields that make ``rigid-body-ball``'s TDBs ball bearings (also ``flexible-ball``'s).
_BALL_TDB_FIELDS = ("kind", "ring_mass", "race_inertia", "race_viscous_drag",
                    "race_coulomb_drag", "balls", "ball_diameter", "pitch_diameter",
                    "bearing_clearance", "contact_law", "contact_stiffness", "contact_damping",
                    "restitution", "impact_speed", "ball_damping", "mount_damping",
                    "slip_regularisation")


#: ROSS's magnets of ``rotor_amb_example``, as its ``MagneticBearingElement`` computes them
#: (200 turns, 1e-4 m^2 poles at 0.392 rad, 1 mm gap, 1 A bias: ``k_i = 4 i0 cos(alpha) mu_0
#: N^2 A / (4 g0^2)``, ``k_s = k_i i0 / g0``): ``-k_s`` (N/m) and ``k_i`` (N/A).
ROSS_RIG_FORCE_DISPLACEMENT = 4645.268645827145
ROSS_RIG_FORCE_CURRENT = 4.645268645827145


def ross_rig() -> Machine:
    """ROSS's magnetic bearing test rig with gains that levitate it, and TDBs (module docstring).

    >>> m = ross_rig()
    >>> [a.position for a in m.ambs], [t.position for t in m.tdbs]
    ([0.153, 0.5669], [0.1804, 0.5457])
    """
    rotor = ross_rig_rotor()
    nodes = rotor.node_positions
    speed = 400.0
    k_s, k_i = ROSS_RIG_FORCE_DISPLACEMENT, ROSS_RIG_FORCE_CURRENT
    gains = placed_pid(rotor.mass / 2.0, k_s, k_i, 200.0, 0.2, 0.05)
    magnet = {"air_gap": 1e-3, "force_displacement": k_s, "force_current": k_i,
              "derivative_filter_time": 1e-4, "current_limit": 10.0,
              "pole_angle_deg": math.degrees(0.392)}
    ambs = tuple(AMBStation(name=f"amb{n}", position=float(nodes[n]), **magnet, **gains)
                 for n in AMB_NODES)
    ring = {"clearance": 0.5e-3, "ring_mass": 0.1, "mount_stiffness": 1.25e7,
            "mount_damping": 500.0, "contact_stiffness": 2e8, "friction_coefficient": 0.1,
            "journal_radius": 0.02495}
    tdbs = tuple(TDBStation(name=f"tdb{n}", position=float(nodes[n]), **ring) for n in (15, 41))
    u = rotor.mass * 2.5e-3 / speed                 # kg m, G 2.5, at the midspan disk
    return Machine(name="ross-rig", rotor=rotor, ambs=ambs, tdbs=tdbs,
                   unbalances=(Unbalance(position=float(nodes[28]), magnitude=u),),
                   speed=speed, max_speed=1200.0)


def flywheel_ball() -> Machine:
    """A vacuum flywheel-like machine on ball TDBs (values in the module docstring)."""
    rotor = cylinder(0.16, 0.5)
    speed = 3000.0
    ambs = _two_plane_ambs(rotor.mass, (0.1, 0.4), 2.0e6, 400.0, 3.0)
    ball = {k: getattr(rigid_body_ball().tdbs[0], k) for k in _BALL_TDB_FIELDS}
    tdbs = (TDBStation(name="nde-tdb", position=0.04, clearance=0.25e-3, **ball),
            TDBStation(name="de-tdb", position=0.46, clearance=0.25e-3, **ball))
    u = rotor.mass * 1.0e-3 / speed / 2.0          # kg m a plane, G 1
    unbalances = (Unbalance(position=0.15, magnitude=u, phase_deg=0.0),
                  Unbalance(position=0.35, magnitude=u, phase_deg=90.0))
    return Machine(name="flywheel-ball", rotor=rotor, ambs=ambs, tdbs=tdbs,
                   unbalances=unbalances, speed=speed, max_speed=3300.0)


MACHINES = {"rigid-body": rigid_body, "rigid-body-ball": rigid_body_ball,
            "flexible": flexible, "flexible-ball": flexible_ball, "ross-rig": ross_rig,
            "flywheel-ball": flywheel_ball}


def machine_run(name: str) -> MachineRun:
    """The run a shipped machine comes with: the defaults, in vacuum for ``flywheel-ball``.

    >>> machine_run("flywheel-ball").thermal.vacuum, machine_run("rigid-body").thermal.vacuum
    (True, False)
    """
    machine(name)                                  # refuses an unknown name
    return MachineRun(thermal=Thermal(vacuum=True)) if name == "flywheel-ball" else MachineRun()


def machine(name: str) -> Machine:
    """A shipped machine by name (:data:`MACHINES`)."""
    if name not in MACHINES:
        raise ParameterError("machine", name, "one of " + ", ".join(sorted(MACHINES)))
    return MACHINES[name]()
