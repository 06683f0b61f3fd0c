"""Figures an engineer reads (issue 22, item 4): the corner drawings name every hardpoint,
show the baseline beside the optimised design with a key to every marker and a 3D view
with its three axes labelled; no legend covers data."""

from types import SimpleNamespace as NS

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from suspopt.documents.report_data import AxleData
from suspopt.report import figures as F
from suspopt.report.figures_geometry import geometry
from suspopt.report.figures_stop import braking_stop
from suspopt.report.style import BASELINE

POINTS = {"wheel_center": [0.0, 700.0, 0.0], "spindle": [0.0, 640.0, 0.0],
          "lca_outer": [0.0, 650.0, -150.0], "uca_outer": [10.0, 620.0, 150.0],
          "lca_front": [200.0, 300.0, -160.0], "lca_rear": [-200.0, 300.0, -170.0],
          "uca_front": [150.0, 380.0, 120.0], "uca_rear": [-150.0, 380.0, 130.0],
          "tierod_outer": [-120.0, 640.0, -60.0], "tierod_inner": [-140.0, 320.0, -50.0]}
LINKS = [["lca_front", "lca_outer"], ["lca_rear", "lca_outer"], ["uca_front", "uca_outer"],
         ["uca_rear", "uca_outer"], ["tierod_inner", "tierod_outer"],
         ["wheel_center", "lca_outer"], ["wheel_center", "uca_outer"],
         ["wheel_center", "tierod_outer"], ["wheel_center", "spindle"]]


def _axle():
    moved = {k: [v[0], v[1], v[2] + (15.0 if k == "lca_front" else 0.0)] for k, v in POINTS.items()}
    z = list(np.linspace(-50, 50, 11))
    sweep = {"x": z, "rc_height_mm": [80.0 - 0.5 * t for t in z]}
    return AxleData.model_validate({
        "name": "test corner", "type": "double_wishbone", "side": "left",
        "loaded_radius_mm": 300.0, "links": LINKS,
        "points": {"baseline": POINTS, "optimised": moved},
        "sweeps": {"travel": {"baseline": sweep, "optimised": sweep}}})


def test_the_corner_drawing_names_every_hardpoint_and_keys_its_markers():
    fig = geometry(_axle())
    views = [ax for ax in fig.axes if ax.name != "3d"]
    assert len(views) == 3
    for ax in views:                     # every hardpoint named in each view, once
        names = [n for t in ax.texts for n in t.get_text().split(", ")]
        assert sorted(names) == sorted(POINTS)
    (ax3,) = [ax for ax in fig.axes if ax.name == "3d"]
    assert [ax3.get_xlabel(), ax3.get_ylabel(), ax3.get_zlabel()] == ["x [mm]", "y [mm]", "z [mm]"]
    w, h = (ax3.get_position().width * fig.get_size_inches()[0],
            ax3.get_position().height * fig.get_size_inches()[1])
    assert min(w, h) > 3.0                          # inches: larger than a quarter page
    keys = [t.get_text() for lg in fig.legends for t in lg.get_texts()]
    for k in ("wheel centre", "contact patch", "roll centre", "ground", "tyre outline"):
        assert any(k in t for t in keys), k
    assert any(t.startswith("baseline") for t in keys) and any(t.startswith("optimised") for t in keys)
    # the baseline drawn beside the optimised: its moved link in grey, dashed
    front = views[0]
    grey = [np.column_stack([ln.get_xdata(), ln.get_ydata()]) for ln in front.lines
            if ln.get_color() == BASELINE and ln.get_linestyle() == "--"]
    link = np.array([[POINTS[k][1], POINTS[k][2]] for k in ("lca_front", "lca_outer")])
    assert any(np.allclose(xy[k:k + 2], link) for xy in grey for k in range(len(xy) - 1))
    # the roll centre on the centreline, at its height above the contact patch
    rc = [ln for ln in front.lines if ln.get_marker() == "D"]
    assert {float(ln.get_xdata()[0]) for ln in rc} == {0.0}
    assert float(rc[0].get_ydata()[0]) == pytest.approx(-300.0 + 80.0)


def _series(n=40):
    t = np.linspace(0.0, 1.0, n)
    return t, {k: list(np.sin(3 * t + i) * (i + 1)) for i, k in enumerate(
        ("speed_kmh", "decel_g", "distance_m", "pitch_deg", "slip_front", "slip_rear",
         "lift_mm", "current_A",
         "speed_rad_s", "load_N", "driver_acc_m_s2", "travel_fl_mm", "tyre_load_fl_N",
         "roll_deg", "camber_front_deg", "camber_rear_deg"))}


def _figures():
    t, y = _series()
    trace = NS(t_s=list(t), ay_g=list(t), **y)
    runs = {"baseline": trace, "optimised": NS(t_s=list(t), ay_g=list(t),
                                                **{k: [1.1 * v for v in y[k]] for k in y})}
    f = list(np.geomspace(0.3, 30, 40))
    frf = {d: {k: list(np.geomspace(1, 100, 40) * (1 + (d == "baseline")))
               for k in ("driver_acceleration", "heave_acceleration", "travel_fl", "tyre_load_fl")}
           for d in ("baseline", "optimised")}
    # the showcase's side loads: seven cases filling the panel's height
    cases = ["static", "braking", "cornering.inner", "cornering.outer", "brake_in_turn.inner",
             "brake_in_turn.outer", "bump"]
    z = list(np.linspace(-30, 30, 21))
    side = {d: {c: [500.0 * (k + 1) + 10 * x * (1 + (d == "baseline")) for x in z]
                for k, c in enumerate(cases)} for d in ("baseline", "optimised")}
    inc = NS(deg=list(range(-20, 31, 2)), design_deg=15.0,
             side_load_N={c: [abs(d - 5 * k) * 100.0 for d in range(-20, 31, 2)]
                          for k, c in enumerate(cases)})
    history = [NS(iteration=k, objective=1.0 / (k + 1), inf_pr=10.0 ** -k, inf_du=10.0 ** -(k / 2))
               for k in range(12)]
    yield F.ride_frf(NS(f_hz=f, frf=frf))
    yield F.ride_bump(runs)
    yield F.roll_ramp(NS(ramp=runs))
    yield braking_stop(NS(stop=runs, abs=True, abs_slip_low=0.14, abs_slip_high=0.25))
    yield F.strut_travel(NS(cases=cases, travel_mm=z, side_load_N=side))
    yield F.strut_inclination(NS(cases=cases, inclination=inc))
    yield F.adjuster_lift(NS(sim={d: {"t": list(t), **y} for d in ("baseline", "optimised")}))
    yield F.solver_history(history)
    c = {"x": list(np.linspace(-50, 50, 21)), "camber_deg": list(np.linspace(2, -2, 21)),
         "toe_deg": list(np.linspace(-0.1, 0.1, 21))}
    yield F.kinematics({"baseline": c, "optimised": c}, "travel",
                       {"toe_deg": [(-30.0, 30.0, -0.05, 0.05)]})
    yield geometry(_axle())


def test_no_legend_covers_data_or_a_panel():
    """Every figure's legend lies outside each of its panels (in figure coordinates),
    so no curve's point falls inside it."""
    for fig in _figures():
        renderer = FigureCanvasAgg(fig).get_renderer()
        legends = fig.legends + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
        assert legends, fig
        for lg in legends:
            box = lg.get_window_extent(renderer)
            for ax in fig.axes:
                assert not box.overlaps(ax.get_window_extent(renderer)), (
                    [t.get_text() for t in lg.get_texts()], ax.get_ylabel())
                if ax.name == "3d":
                    continue
                ext = ax.get_window_extent(renderer)
                for ln in ax.lines:
                    xy = ln.get_transform().transform(np.column_stack(
                        [ln.get_xdata(), ln.get_ydata()]).astype(float))
                    shown = np.isfinite(xy).all(axis=1) & (xy[:, 0] >= ext.x0) & (
                        xy[:, 0] <= ext.x1) & (xy[:, 1] >= ext.y0) & (xy[:, 1] <= ext.y1)
                    assert not box.count_contains(xy[shown]), ln.get_label()


def test_log_axes_are_labelled_without_mathtext():
    """Decades as 10⁻⁸ in plain text (mathtext's parser was most of a log figure's
    drawing time), frequencies as plain numbers; the labels say the tick's value."""
    from suspopt.report.figures import _decade
    assert [_decade(v) for v in (1e-8, 1.0, 1e3, 3.0)] == ["10⁻⁸", "10⁰", "10³", "3"]
    history = [NS(iteration=k, objective=1.0, inf_pr=10.0 ** -k, inf_du=10.0 ** -k)
               for k in range(12)]
    fig = F.solver_history(history)
    FigureCanvasAgg(fig).draw()
    labels = [t.get_text() for t in fig.axes[1].get_yticklabels() if t.get_text()]
    assert labels and all("$" not in t for t in labels) and "10⁻⁴" in labels
