"""The simulation engine: parameter types, packing, the compiled integrator, runs and results.

Layers below it: :mod:`ambcontact.physics` (the compiled force kernels).
The engine imports neither the closed-form theory, the files, the reports
nor the command line (``tests/unit/test_architecture.py`` checks it).

Modules
-------
model
    Frozen, validated parameter types (:class:`~ambcontact.engine.model.Scenario` ...).
validation
    The field checks those types share.
inputs
    The named inputs of a packed model.
integrator
    Compiled DOP853 and DOPRI5 with contact events, breakpoints and the rotating frame.
integration
    Its driver: work arrays, calls in parts, a model's evaluation at a state.
core
    The compiled core, prepared once (a phase of its own).
runs
    A run integrated in segments, and its typed run state.
state_layout
    The named blocks of a state vector.
checkpoint
    Shared histories: the common start of many runs.
result
    The Result type of a scenario's run, its status and contact episodes.
analysis
    Steady-state numbers of a result and its JSON summary.

A scenario runs on the one engine through :mod:`ambcontact.machine.scenario_run`
(``ambcontact.simulate``).
"""
