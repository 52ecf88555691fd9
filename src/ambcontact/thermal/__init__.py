"""Thermal models of a touchdown bearing, in numpy and scipy only.

Below the ``machine`` layer; a coast-down (:mod:`ambcontact.coastdown`)
couples them to the dynamics window by window
(``docs/design.md#thermal-network-of-a-tdb``, ``docs/design.md#coast-downs``):

* :mod:`.network`: a lumped thermal network as arrays (capacities ``C``,
  conductances ``G``, conductances to the ambient ``g``), its rates
  ``dT/dt``, steady state (one linear solve), time constants and a
  standalone integration (:func:`scipy.integrate.solve_ivp`) with its
  energy books;
* :mod:`.tdb_network`: the network of one ball TDB (journal, inner race,
  ball set, outer race, housing) and of one bushing TDB (journal, bushing,
  housing) from geometry and material, with the conductance formulas and
  their references, and the split of each heat between its two bodies;
* :mod:`.growth`: the radial thermal growth of journal and races, the
  TDB's radial clearance and the ball set's internal clearance under
  temperatures, the thermal preload once that closes, and a seizure
  criterion;
* :mod:`.friction_moment`: Palmgren's load- and speed-dependent friction
  moment of a rolling bearing, ``M = M0 + M1``, in SI at the interface;
* :mod:`.lubricant`: a lubricant's viscosity at its temperature (ASTM D341's
  Walther equation through its viscosities at 40 C and 100 C).

Every temperature is in kelvin; every other quantity SI.
"""
