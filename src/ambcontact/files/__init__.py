"""Files: scenario files (TOML in and out) and results files (NetCDF, CSV).

Modules
-------
serialize
    Scenarios as dictionaries of tables (the common form of TOML and NetCDF metadata).
scenario_file
    Commented TOML scenario files.
results
    Results to NetCDF (with the scenario as metadata) and back, and to CSV.
interrupts
    Writes that hold Ctrl-C back until they finish.
"""
