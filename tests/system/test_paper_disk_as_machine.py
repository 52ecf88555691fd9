"""The paper's scenario file read by the machine commands, as the one-disk machine it describes.

References: the paper's linearised AMB (natural frequency 638 rad/s, damping ratio
0.086, docs/design.md#data-set), which the closed loop's modes must show,
and the input adapter (``ambcontact.machine.disk_scenario``).
"""

from __future__ import annotations

import json

import pytest

from ambcontact.cli.commands import main


@pytest.fixture
def paper_file(tmp_path, capsys):
    def write(case: str):
        assert main(["preset", "paper", "--case", case]) == 0
        path = tmp_path / f"{case}.toml"
        path.write_text(capsys.readouterr().out)
        return str(path)
    return write


def test_the_modes_of_the_papers_disk_are_its_linearised_amb(paper_file, capsys):
    assert main(["modes", paper_file("fig1"), "--json"]) == 0
    modes = json.loads(capsys.readouterr().out)
    assert modes["whirl"] == ["forward", "backward"]           # the isotropic disk's pair
    assert modes["natural_frequencies_rad_s"] == pytest.approx([638.0, 638.0], rel=1e-12)
    assert modes["damping_ratios"] == pytest.approx([0.086, 0.086], rel=1e-12)


def test_the_papers_disk_drops_with_its_spin_held(paper_file, capsys):
    assert main(["drop", paper_file("fig4"), "--held-spin", "--t-end", "0.2", "--json",
                 "-q"]) == 0
    drop = json.loads(capsys.readouterr().out)
    assert drop["machine"] == "paper-disk"
    assert [t["name"] for t in drop["tdbs"]] == ["tdb"]
    assert drop["contact_episodes"] > 0          # kicked into its TDB (Fig 4), then dropped


@pytest.mark.parametrize("command", [["drop"], ["coastdown"]])
def test_a_free_spin_of_the_papers_disk_asks_for_its_polar_inertia(paper_file, capsys,
                                                                   command):
    """The paper gives the disk no polar moment of inertia: a free spin is refused, and the
    message names the field, not a traceback."""
    assert main([*command, paper_file("fig4"), "-q"]) == 2
    assert "rotor.polar_inertia = 0.0: must be above 0 for a free spin" in (
        capsys.readouterr().err)
