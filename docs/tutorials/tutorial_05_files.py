"""
Scenario files and results files
================================

A whole case lives in a commented TOML file (:mod:`ambcontact.files.scenario_file`),
and a run's results in a NetCDF file with the scenario as metadata, or in a
CSV table (:mod:`ambcontact.files.results`). The command line reads and
writes the same files (``ambcontact preset``, ``ambcontact simulate
case.toml --out run.nc --csv run.csv``, ``ambcontact plot run.nc``).

Everything here is written into a temporary directory. SI units; angles in
degrees; positions ``(x, y)`` in the fixed frame; every phase (the
unbalance's, the synchronous AMB force's and the TDB whirl's) measured from
the key mark.
"""

# %%
# A scenario as TOML
# ------------------
# :func:`~ambcontact.files.scenario_file.to_toml` writes every key with its
# meaning and unit.

import tempfile
from pathlib import Path

from ambcontact import presets, scenario_file

case = presets.paper("fig5")
text = scenario_file.to_toml(case)
print(text)

# %%
# Save it, load it back: the same frozen scenario.

folder = Path(tempfile.mkdtemp(prefix="ambcontact-tutorial-"))
path = scenario_file.save_scenario(case, folder / "fig5.toml")
print(path.name, "->", scenario_file.load_scenario(path) == case)

# %%
# Partial files
# -------------
# A file may give only what differs from the paper's data set; a misspelt
# key is named by its dotted path, with the closest known key.

partial = folder / "stronger.toml"
partial.write_text("""
[initial]
rotor_velocity = [0.3, 0.0]  # m/s: the kick of Figs 1 and 4
[amb_force]
amplitude = 340.0       # N, ramped from ramp_start over ramp_time
phase_deg = 150.0       # from the key mark
[solver]
t_end = 0.3
""", encoding="utf-8")
stronger = scenario_file.load_scenario(partial)
print(stronger.amb_force, "| t_end:", stronger.solver.t_end)
print("the Fig. 6a case, cut at 0.3 s:", stronger == presets.paper("fig6a").with_solver(t_end=0.3))

from ambcontact.errors import ParameterError

try:
    scenario_file.from_toml("[tdb]\nmount_stiffnes = 6e7\n")
except ParameterError as err:
    print("error:", err)

# %%
# Results to NetCDF and back
# --------------------------
# :func:`~ambcontact.files.results.save_netcdf` stores the time histories
# (complex positions as their x and y parts), the contact episodes, the
# solver statistics and the scenario; :func:`~ambcontact.files.results.load_netcdf`
# rebuilds the :class:`~ambcontact.engine.result.Result`.

from ambcontact import io, simulate

result = simulate(stronger)
nc = folder / "stronger.nc"
io.save_netcdf(result, nc)
back = io.load_netcdf(nc)
print(f"{nc.name}: {nc.stat().st_size / 1e3:.0f} kB;",
      "same scenario:", back.scenario == result.scenario,
      "| same episodes:", back.episodes == result.episodes,
      "| same orbit:", bool((back.rotor_position == result.rotor_position).all()))

# %%
# The file is plain NetCDF-4: any NetCDF reader sees it, e.g. xarray
# (:func:`~ambcontact.files.results.to_dataset` gives the same dataset
# without a file).

import xarray as xr

with xr.open_dataset(nc) as ds:
    print(ds)

# %%
# CSV
# ---
# :func:`~ambcontact.files.results.save_csv` writes one row per output
# sample, each column named with its unit (episodes and metadata only go to
# NetCDF).

csv = folder / "stronger.csv"
io.save_csv(result, csv)
lines = csv.read_text(encoding="utf-8").splitlines()
print(len(lines) - 1, "rows; columns:")
print(lines[0].replace(",", ", "))

# %%
# A loaded result draws like a fresh one:

from ambcontact import plotting

fig_loaded = plotting.orbits(back, title="Fig. 6a set-up, loaded from stronger.nc")

# %%
# Clean up the temporary directory.

import shutil

shutil.rmtree(folder)
