"""Named inputs of a packed machine: each name writes its own slots.

Reference: the slot table of a machine (``physics/layout.py``),
docs/design.md#state-layout.
"""

import math

import pytest

from ambcontact import presets
from ambcontact.engine.inputs import INPUTS
from ambcontact.errors import ParameterError
from ambcontact.machine.packing import pack_machine
from ambcontact.physics import layout as ML


@pytest.mark.parametrize(("packed", "layout"), [
    (pack_machine(*presets.paper_machine("fig4")), ML),
    (pack_machine(presets.machine("rigid-body"), presets.machine_run("rigid-body")), ML),
], ids=["paper-disk", "rigid-body"])
def test_each_named_input_lands_in_its_models_slots(packed, layout):
    p = packed.p.copy()
    packed.set_input(p, "amb_force.amplitude", 12.5)
    packed.set_input(p, "amb_force.phase_deg", 30.0)
    packed.set_input(p, "tdb_whirl.radius", 1e-5)
    packed.set_input(p, "tdb_whirl.phase_deg", -120.0)
    packed.set_input(p, "amb_force.ramp_time", 0.0)
    assert p[layout.P_AMBF_AMP] == 12.5 and p[layout.P_WHIRL_RADIUS] == 1e-5
    assert (p[layout.P_AMBF_COS], p[layout.P_AMBF_SIN]) == (
        math.cos(math.radians(30.0)), math.sin(math.radians(30.0)))
    assert (p[layout.P_WHIRL_COS], p[layout.P_WHIRL_SIN]) == (
        math.cos(math.radians(-120.0)), math.sin(math.radians(-120.0)))
    assert p[layout.P_AMBF_TIME] == 0.0
    changed = {i for i in range(p.size) if p[i] != packed.p[i]}
    slots = {getattr(layout, s) for name in INPUTS for s in INPUTS[name]}
    assert changed <= slots                      # nothing but the inputs' slots


def test_a_name_that_is_no_input_is_refused_naming_the_inputs():
    packed = pack_machine(*presets.paper_machine("fig4"))
    with pytest.raises(ParameterError, match=r"one of amb_force\.amplitude"):
        packed.set_input(packed.p.copy(), "amb_force.amp", 1.0)
