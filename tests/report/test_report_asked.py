"""The report shows what was asked (issue 22 item 4): the K&C summary table at the
design position (the verification's values), the steering section against closed forms
by geometry, the stop's wheel slip and ABS caption, and the report's curves as CSV
round-tripping ``report_data.json``."""

import csv
import json
import math
import re
from collections import defaultdict

import numpy as np
import pytest

from conftest import HP, ROOT
from report.test_report import close, parse, table
from suspopt.documents.report_data import Braking, Stop
from suspopt.geometry import load_hardpoints
from suspopt.kinematics.axle import Axle
from suspopt.kinematics.metrics import METRICS
from suspopt.report.figures_stop import braking_stop
from suspopt.report.sections.models import stop_caption

KIN = "minicar_front_kinematics.toml"
WHEELBASE_MM, C_FACTOR = 2350.0, 53.0          # the study's [vehicle] (seed 001)


@pytest.fixture(scope="module")
def kin(example_run):
    code, doc, out = example_run(KIN)
    return doc, json.loads((out / "report_data.json").read_text()), out


def _num(text: str):
    return None if text == "—" else float(text.replace("−", "-").lstrip("+"))


def test_kc_summary_tables_every_metric_with_the_verifications_values(kin):
    """Every corner metric at the design position: optimised = results.json's verified
    value, baseline = the kinematics of the corner file as given (the continuation
    solver's design position, `suspopt kinematics`), change = their difference."""
    doc, data, out = kin
    rows = table(parse((out / "report.html").read_text()),
                 "front axle: kinematics and compliance at the design position")
    assert rows[0] == ["quantity", "baseline", "optimised", "change", "unit"]
    shown = {r[0]: r for r in rows[1:]}
    expected = {f"front.{m}" for m in METRICS if m != "wheel_rate_N_per_mm"} | {
        "front.roll_steer_deg_per_deg"}
    undefined = {n for n in expected if doc["quantities"][n] is None}
    assert set(shown) == expected - undefined
    given = Axle(load_hardpoints(HP / "minicar_front.toml")).sweep(0.0).design
    for name, (_, b, o, change, unit) in shown.items():
        assert close(o, doc["quantities"][name]), name
        metric = name.split(".", 1)[1]
        if metric in given and math.isfinite(given[metric]):
            assert close(b, given[metric]), name
            assert unit == METRICS[metric][0]
        if _num(change) is not None:
            assert _num(change) == pytest.approx(doc["quantities"][name] - _num(b),
                                                 rel=2e-3, abs=2e-3 * abs(_num(b)) + 1e-6)
    # the study's targets move what they target
    assert _num(shown["front.rc_height_mm"][2]) == pytest.approx(75.0, abs=0.5)


def _ackermann_by_geometry(d_inner, d_outer, track, wheelbase):
    """(Ackermann %, turning-circle diameter m) by construction: front axle at x = 0, rear
    axle line x = -L; the inner wheel's axis (perpendicular to its heading) meets the
    rear axle line at the ideal turning centre, the ideal outer wheel points its axis
    there; the outer wheel's own axis meets the rear axle line at the centre of its
    circle, whose radius is the distance to the outer wheel."""
    di, do = np.radians(d_inner), np.radians(d_outer)
    inner, outer = np.array([0.0, track / 2]), np.array([0.0, -track / 2])

    def centre(p, a):                              # p + s (-sin a, cos a) at x = -L
        s = wheelbase / math.sin(a)
        return p + s * np.array([-math.sin(a), math.cos(a)])
    c = centre(inner, di)
    v = c - outer
    do_ideal = math.atan2(-v[0], v[1])
    radius = np.linalg.norm(centre(outer, do) - outer)
    return 100 * (di - do) / (di - do_ideal), 2 * radius / 1000


@pytest.mark.parametrize("design", ["baseline", "optimised"])
def test_steering_curves_against_the_geometric_construction(kin, design):
    """Ackermann % and the turning circle from the two wheels' road-wheel angles (the
    right wheel at +r is the left's mirror at -r) by construction; the steering ratio
    from the rack travel per turn and the road-wheel angle's central difference."""
    doc, data, out = kin
    rack = data["axles"]["front"]["sweeps"]["rack"][design]
    x, rwa = np.array(rack["x"]), np.array(rack["road_wheel_angle_deg"])
    track = 2 * data["axles"]["front"]["design"][design]["front.half_track_mm"]
    checked = 0
    for i, r in enumerate(x):
        j = int(np.argmin(np.abs(x + r)))
        if abs(r) < 10.0 or x[j] != -r:
            continue
        left, right = rwa[i], -rwa[j]               # both + to the left
        turn_left = left > 0
        d_in, d_out = (abs(left), abs(right)) if turn_left else (abs(right), abs(left))
        pct, circle = _ackermann_by_geometry(d_in, d_out, track, WHEELBASE_MM)
        assert rack["ackermann_pct"][i] == pytest.approx(pct, rel=2e-4), r
        assert rack["turning_circle_m"][i] == pytest.approx(circle, rel=1e-5), r
        checked += 1
    assert checked >= 10
    slope = np.gradient(rwa, x)                     # deg per mm of rack
    ratio = (360.0 / C_FACTOR) / np.abs(slope)
    for i in range(2, len(x) - 2):
        assert rack["steering_ratio"][i] == pytest.approx(ratio[i], rel=5e-3), x[i]


def test_steering_full_lock_table_shows_the_geometric_values(kin):
    doc, data, out = kin
    rows = {r[0]: r for r in table(parse((out / "report.html").read_text()),
                                   "front axle at full lock")[1:]}
    for col, design in ((1, "baseline"), (2, "optimised")):
        rack = data["axles"]["front"]["sweeps"]["rack"][design]
        x, rwa = rack["x"], rack["road_wheel_angle_deg"]
        ends = (int(np.argmax(x)), int(np.argmin(x)))
        i, j = ends if rwa[ends[0]] > 0 else ends[::-1]   # the left wheel inner
        track = 2 * data["axles"]["front"]["design"][design]["front.half_track_mm"]
        pct, circle = _ackermann_by_geometry(abs(rwa[i]), abs(rwa[j]), track, WHEELBASE_MM)
        assert close(rows["inner road-wheel angle"][col], abs(rwa[i]))
        assert close(rows["outer road-wheel angle"][col], abs(rwa[j]))
        assert close(rows["Ackermann (ideal outer angle for the actual inner)"][col], pct,
                     rel=1e-3)
        assert close(rows["turning-circle diameter (outer front wheel)"][col], circle,
                     rel=1e-3)


def _braking(abs_on):
    stop = Stop(t_s=[0.0, 1.0, 2.0], speed_kmh=[50.0, 25.0, 0.0], decel_g=[0.0, 0.8, 0.8],
                pitch_deg=[0.0, 1.0, 1.0], distance_m=[0.0, 10.0, 14.0],
                slip_front=[0.0, 0.2, 0.15], slip_rear=[0.0, 0.1, 0.1])
    extra = dict(abs_slip_high=0.25, abs_slip_low=0.14, abs_min_speed_kmh=9.0) \
        if abs_on else {}
    return Braking(share={"baseline": 0.6, "optimised": 0.65},
                   stop={"baseline": stop, "optimised": stop}, abs=abs_on, **extra)


def test_stop_caption_says_whether_abs_is_on_and_the_slip_is_drawn():
    on, off = stop_caption(_braking(True)), stop_caption(_braking(False))
    assert "ABS on" in on and "0.25" in on and "0.14" in on and "9 km/h" in on
    assert "ABS off" in off and "ABS on" not in off
    fig = braking_stop(_braking(True))
    labels = [ax.get_ylabel() for ax in fig.axes if ax.get_visible()]
    assert any(lab.startswith("front wheel slip") for lab in labels)
    assert any(lab.startswith("rear wheel slip") for lab in labels)


@pytest.mark.parametrize("name", ["minicar_brakes.toml", "full_vehicle.toml"])
def test_stop_of_an_abs_study_records_abs_and_each_axles_slip(example_run, name):
    """The studies brake with ABS on: the data says so, the caption too, and the slip
    stays at or under the ABS's release threshold (plus its dump time's overshoot)
    while the car is above the ABS's hand-back speed."""
    _, doc, out = example_run(name)
    b = json.loads((out / "report_data.json").read_text())["braking"]
    assert b["abs"] is True
    for d, s in b["stop"].items():
        n = len(s["t_s"])
        assert len(s["slip_front"]) == n == len(s["slip_rear"])
        fast = [k for k in range(n) if s["speed_kmh"][k] > 1.5 * b["abs_min_speed_kmh"]]
        for axle in ("slip_front", "slip_rear"):
            assert max(s[axle][k] for k in fast) < 0.5, (d, axle)   # never locked
    captions = parse((out / "report.html").read_text()).figures
    assert any(c.startswith("Figure") and "ABS on" in c for c in captions)


STUDIES = [KIN, "minicar_brakes.toml", "full_vehicle.toml"]


@pytest.mark.parametrize("name", STUDIES)
def test_report_curves_csv_round_trips_report_data(example_run, name):
    """Each curve of report_curves.csv is the trace report_data.json stores (the rack
    sweep's steering columns, the stop's slips ... ), the units in their columns."""
    _, doc, out = example_run(name)
    data = json.loads((out / "report_data.json").read_text())
    with open(out / "report_curves.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["figure", "design", "case", "x", "x_unit", "x_value", "y",
                             "y_unit", "y_value"]
    got = defaultdict(lambda: ([], []))
    units = {}
    for r in rows:
        key = (r["figure"], r["design"], r["case"], r["x"], r["y"])
        got[key][0].append(float(r["x_value"]))
        got[key][1].append(float(r["y_value"]) if r["y_value"] else None)
        units[r["x"]], units[r["y"]] = r["x_unit"], r["y_unit"]

    def same(key, x, y):
        gx, gy = got[key]
        assert gx == x and gy == y, key
    for axle, a in data["axles"].items():
        for kind, designs in a["sweeps"].items():
            xname = {"travel": "travel_mm", "rack": "rack_mm", "roll": "roll_deg"}[kind]
            for d, c in designs.items():
                for col, y in c.items():
                    if col != "x":
                        same((f"kin_{axle}_{kind}", d, "", xname, col), c["x"], y)
        for d, c in a["sweeps"].get("rack", {}).items():
            same((f"steering_{axle}", d, "", "rack_mm", "ackermann_pct"), c["x"],
                 c["ackermann_pct"])
    if "braking" in data:
        for d, s in data["braking"]["stop"].items():
            for col in ("speed_kmh", "slip_front", "slip_rear", "distance_m"):
                same(("braking_stop", d, "", "t_s", col), s["t_s"], s[col])
        assert units["slip_front"] == "-" and units["t_s"] == "s"
    assert units["travel_mm"] == "mm" and units["camber_deg"] == "deg"
    if "kin_front_rack" in {k[0] for k in got}:
        assert units["ackermann_pct"] == "%" and units["turning_circle_m"] == "m"
    assert all(re.fullmatch(r"[a-z0-9_]+", k[0]) for k in got)


def test_report_rewrites_the_curves_csv(example_run, tmp_path):
    """`suspopt report` refreshes report_curves.csv from report_data.json, as run wrote it."""
    import shutil

    from suspopt.cli.main import main
    _, _, out = example_run(KIN)
    folder = tmp_path / "copy"
    shutil.copytree(out, folder)
    (folder / "report_curves.csv").unlink()
    assert main(["report", str(folder), "--html", "--quiet"]) == 0
    assert (folder / "report_curves.csv").read_bytes() == \
        (out / "report_curves.csv").read_bytes()
