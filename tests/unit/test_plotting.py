"""Plotting: each function returns a Figure with labelled axes and the clearance circle."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ambcontact import presets, simulate
from ambcontact.errors import ParameterError
from ambcontact.files.results import load_netcdf, save_netcdf
from ambcontact.report import figures as plotting


@pytest.fixture(scope="module")
def free():
    """Paper Fig. 3: contact-free, linearised AMB."""
    return simulate(presets.paper("fig3"))


@pytest.fixture(scope="module")
def rub():
    """Paper Fig. 4, shortened: nonlinear AMB, kicked into contact."""
    return simulate(presets.paper("fig4").with_solver(t_end=0.05))


@pytest.fixture(scope="module")
def ramp():
    """Paper Fig. 6b with an early, short ramp of synchronous AMB force."""
    s = presets.paper("fig6b")
    return simulate(s.replace(amb_force=s.amb_force.replace(ramp_start=0.01, ramp_time=0.02))
                    .with_solver(t_end=0.05))


@pytest.fixture(scope="module")
def whirl():
    """Paper Fig. 8 with an early, short ramp of TDB whirl."""
    s = presets.paper("fig8")
    return simulate(s.replace(tdb_whirl=s.tdb_whirl.replace(ramp_start=0.01, ramp_time=0.02))
                    .with_solver(t_end=0.05))


def clearance_radius(ax: Axes) -> float:
    """Radius (in the axes' units) of the dashed clearance circle drawn in ``ax``."""
    lines = [ln for ln in ax.get_lines()
             if ln.get_label().startswith(plotting.CLEARANCE_LABEL)]
    assert len(lines) == 1
    line = lines[0]
    assert line.get_linestyle() == "--"
    r = np.hypot(line.get_xdata(), line.get_ydata())
    np.testing.assert_allclose(r, r[0], rtol=1e-12)
    return float(r[0])


def test_orbit_fixed(rub):
    ax = plotting.orbit_fixed(rub)
    assert isinstance(ax.figure, Figure)
    assert ax.get_xlabel().startswith("x (mm)")
    assert ax.get_ylabel().startswith("y (mm)")
    assert clearance_radius(ax) == pytest.approx(0.4)
    assert ax.get_aspect() == 1.0
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "TDB centre" in labels
    rotor = next(ln for ln in ax.get_lines() if ln.get_label() == "rotor centre")
    np.testing.assert_allclose(rotor.get_xdata(), rub.rotor_position.real * 1e3)
    assert "TDB centre" not in [ln.get_label() for ln in
                                plotting.orbit_fixed(rub, tdb=False).get_lines()]


def test_orbit_rotating(rub):
    ax = plotting.orbit_rotating(rub)
    assert ax.get_xlabel().startswith("u (mm)")
    assert "rotating frame" in ax.get_xlabel()
    assert r"e^{-i\Omega t}" in ax.get_xlabel()
    assert "key mark along +u" in ax.get_xlabel()
    assert ax.get_ylabel().startswith("v (mm)")
    assert clearance_radius(ax) == pytest.approx(0.4)
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert "start" in labels and "end" in labels
    rotor = next(ln for ln in ax.get_lines() if ln.get_label() == "rotor centre")
    np.testing.assert_allclose(rotor.get_ydata(), rub.rotating_position.imag * 1e3)


def test_draws_into_given_axes(free):
    fig = Figure()
    ax = fig.add_subplot()
    assert plotting.orbit_fixed(free, ax) is ax
    assert plotting.orbit_rotating(free, fig.add_subplot(2, 1, 2)).figure is fig


def test_orbits(free):
    fig = plotting.orbits(free)
    assert isinstance(fig, Figure)
    fixed, rotating = fig.axes
    assert fixed.get_xlabel().startswith("x (mm)")
    assert rotating.get_xlabel().startswith("u (mm)")
    for ax in fig.axes:
        assert clearance_radius(ax) == pytest.approx(0.4)
    assert fig.get_suptitle() == "linear AMB, no control input"
    assert plotting.orbits(free, title="Fig. 3").get_suptitle() == "Fig. 3"


def test_rotating_overlay(rub, ramp, whirl):
    fig = plotting.rotating_overlay([rub, ramp, whirl])
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    assert ax.get_xlabel().startswith("u (mm)")
    assert clearance_radius(ax) == pytest.approx(0.4)
    names = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "nonlinear AMB, no control input" in names
    assert any("AMB force 425 N at -150°" in n and "phase from the key mark" in n
               for n in names)
    assert any("TDB whirl 0.1 mm at +90°" in n and "phase from the key mark" in n
               for n in names)
    assert names.count("start") == 1 and names.count("end") == 1
    custom = plotting.rotating_overlay([rub, ramp], ["a", "b"], title="Fig. 6")
    assert custom.get_suptitle() == "Fig. 6"
    with pytest.raises(ParameterError, match="labels"):
        plotting.rotating_overlay([rub, ramp], ["only one"])
    with pytest.raises(ParameterError, match="results"):
        plotting.rotating_overlay([])


def test_contact_force_with_amb_force_ramp(ramp):
    ax = plotting.contact_force(ramp)
    assert ax.get_xlabel() == "time (s)"
    assert ax.get_ylabel() == "normal contact force (N)"
    (force,) = [ln for ln in ax.get_lines() if ln.get_label() == "normal contact force"]
    np.testing.assert_array_equal(force.get_ydata(), ramp.normal_force)
    twins = [a for a in ax.figure.axes if a is not ax]
    assert len(twins) == 1
    assert twins[0].get_ylabel() == "synchronous AMB force amplitude (N)"
    (amp,) = twins[0].get_lines()
    assert amp.get_ydata()[-1] == pytest.approx(425.0)
    assert amp.get_ydata()[0] == 0.0
    names = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("phase from the key mark" in n for n in names)


def test_contact_force_figure_without_ramp(rub):
    fig = plotting.contact_force_figure(rub)
    assert isinstance(fig, Figure)
    assert len(fig.axes) == 1  # no AMB force: no twin axis
    assert fig.axes[0].get_ylabel() == "normal contact force (N)"


def test_tdb_motion(whirl):
    fig = plotting.tdb_motion(whirl)
    assert isinstance(fig, Figure)
    orbit, radius = fig.axes
    assert "(µm)" in orbit.get_xlabel() and "(µm)" in orbit.get_ylabel()
    assert radius.get_xlabel() == "time (s)"
    assert "(µm)" in radius.get_ylabel()
    (centre,) = [ln for ln in radius.get_lines() if ln.get_label().startswith("TDB centre")]
    np.testing.assert_allclose(centre.get_ydata(), np.abs(whirl.tdb_position) * 1e6)
    assert any(ln.get_label() == "TDB base" for ln in orbit.get_lines())
    assert "phase from the key mark" in fig.get_suptitle()


def test_every_label_states_units(free, rub, ramp, whirl):
    figs = [plotting.orbits(rub), plotting.rotating_overlay([free, rub]),
            plotting.contact_force_figure(ramp), plotting.tdb_motion(whirl)]
    for fig in figs:
        for ax in fig.axes:
            twin = len(ax.get_shared_x_axes().get_siblings(ax)) > 1 and not ax.get_xlabel()
            labels = [ax.get_ylabel()] if twin else [ax.get_xlabel(), ax.get_ylabel()]
            for label in labels:
                assert label and any(u in label for u in ("(mm)", "(µm)", "(s)", "(N)")), label


def test_plots_of_a_loaded_result(ramp, tmp_path):
    save_netcdf(ramp, tmp_path / "ramp.nc")
    fig = plotting.orbits(load_netcdf(tmp_path / "ramp.nc"))
    assert fig.get_suptitle() == plotting.describe(ramp)


def test_save_writes_png(free, tmp_path):
    out = plotting.save(plotting.orbits(free), tmp_path / "orbits")
    assert out.suffix == ".png"
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_save_closes_pyplot_figures(free, tmp_path):
    import matplotlib.pyplot as plt

    fig = plt.figure()
    plotting.orbit_fixed(free, fig.add_subplot())
    number = fig.number
    plotting.save(fig, tmp_path / "pyplot.png")
    assert not plt.fignum_exists(number)


def test_rejects_non_results():
    with pytest.raises(TypeError, match="Result"):
        plotting.orbits(presets.paper("fig3"))
