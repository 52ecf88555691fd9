"""Fuzzing study files: every malformed study file raises one of our errors, never another.

A study file either gives a Study (whose cases are then checked when run)
or a ParameterError naming the key; the command line turns that into one
line and exit code 2.
"""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ambcontact.errors import AmbContactError
from ambcontact.sweep import Study
from ambcontact.sweep.config import study_from_toml

scalars = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**20, 10**20),
    st.booleans(), st.text(max_size=8), st.sampled_from(["linear", "hertz", "fig4"]),
    st.lists(st.floats(allow_nan=True), max_size=3))


def _toml_value(v) -> str:
    """A TOML literal (nan and inf as TOML spells them)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return {"nan": "nan", "inf": "inf", "-inf": "-inf"}.get(repr(v), repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    return "[" + ", ".join(_toml_value(x) for x in v) + "]"

PARAMETERS = ["rotor.speed", "amb_force.amplitude", "kick.speed", "kick.direction_deg",
              "start.radius", "solver.t_end", "rotor.sped", "amb.model", "bogus", "tdb.rigid",
              "contact.law", ""]
axis = st.one_of(st.lists(scalars, max_size=4), scalars,
                 st.fixed_dictionaries({"start": scalars, "stop": scalars, "num": scalars}))


def _inline(v) -> str:
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_inline(x)}" for k, x in v.items()) + "}"
    if isinstance(v, list):
        return "[" + ", ".join(_inline(x) for x in v) + "]"
    return _toml_value(v)


grids = st.dictionaries(st.sampled_from(PARAMETERS), axis, max_size=3)
heads = st.fixed_dictionaries({}, optional={
    "name": scalars, "case": st.sampled_from(["fig1", "fig4", "fig9", ""]),
    "table": st.sampled_from(["grid", "sample", "cases", "gird"])})


@settings(max_examples=800, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(head=heads, grid=grids, n=scalars, seed=scalars)
def test_study_files_parse_or_raise_our_error(head, grid, n, seed):
    lines = []
    if "name" in head:
        lines.append(f"name = {_toml_value(head['name'])}")
    if "case" in head:
        lines += ["[base]", f'case = "{head["case"]}"']
    table = head.get("table", "grid")
    if table == "sample":
        lines += ["[sample]", f"n = {_toml_value(n)}", f"seed = {_toml_value(seed)}",
                  "[sample.ranges]"]
    elif table == "cases":
        lines.append("[[cases]]")
    else:
        lines.append(f"[{table}]")
    lines += [f'"{k}" = {_inline(v)}' for k, v in grid.items()]
    try:
        study = study_from_toml("\n".join(lines))
    except AmbContactError:
        return
    assert isinstance(study, Study) and study.n_cases >= 1
