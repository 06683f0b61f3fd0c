"""The report's content, in the issue's order, as one model that both the HTML and the
PDF render: sections of paragraphs, tables and figures.

Built from ``results.json`` and ``report_data.json`` alone (a report never solves). A
section whose model the study does not use is not built at all.
"""

from __future__ import annotations

import json
import math
import os
import stat
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Callable

from ..optimise.targets import target_kind
from . import figures as F
from .style import FAIL, PASS, fmt, fmt_mm, signed

SWEEP_INDEX = "plots.json"           # the sweep command's plot index (see _sweeps)


@dataclass
class Table:
    caption: str
    columns: list[str]
    rows: list[list[str]]
    numeric: list[bool] | None = None       # right-aligned columns
    row_class: list[str] | None = None      # "pass" / "fail" / ""
    number: int = 0


@dataclass
class Figure:
    key: str
    caption: str
    draw: Callable | None = None            # partial(figure function, its data)
    svg: str | None = None                  # a ready SVG (sweep plots)
    pdf: bytes | None = None
    number: int = 0


@dataclass
class Section:
    id: str
    title: str
    blocks: list = field(default_factory=list)


@dataclass
class Document:
    title: dict
    summary: list[str]
    sections: list[Section]


def load(result_dir) -> tuple[dict, dict]:
    """(results, report data) of a result folder, checked (:mod:`.documents`): an
    InputError in one line when they are not suspopt's."""
    from .documents import check, read_json

    d = Path(result_dir)
    results = read_json(d / "results.json")
    data = read_json(d / "report_data.json")
    check(results, data, d)
    return results, data


def _goal(t) -> str:
    """The goal as the study file gives it (its digits, not a table's)."""
    return target_kind(t["kind"]).goal_text(t["goal"], t.get("tolerance"))


def _where(t) -> str:
    o = t.get("over_travel_mm")
    if not o:
        return "design"
    return f"±{o[1]:g} mm" if o[0] == -o[1] else f"{o[0]:g} to {o[1]:g} mm"


def status_label(results: dict) -> str:
    """The status as a reader should read it: an analyse-mode run solved nothing, so it
    is "analysed" (``results.json`` keeps the solver's ``optimal``, DESIGN.md)."""
    if results.get("mode") == "analyse" and results["status"] == "optimal":
        return "analysed"
    return results["status"]


def build(results: dict, data: dict, result_dir=None, warn=None) -> Document:
    """The document; ``warn(reason)`` hears of a sweep plot left out (the caller says
    whether that is a warning or an error)."""
    targets = results["targets"]
    n_pass = sum(bool(t["pass"]) for t in targets)
    title = {"study": results["study"], "description": results.get("description") or "",
             "vehicle": data.get("vehicle", ""), "date": data.get("date", ""),
             "version": results.get("suspopt_version", ""),
             "sha256": results.get("study_sha256", ""), "status": results["status"],
             "label": status_label(results),
             "study_file": data.get("study_file", "")}
    sections = [_summary(results, data, n_pass), _variables(results), _targets(results, data)]
    sections += [_hardpoints(data), _geometry(data), _kinematics(results, data)]
    for builder in (_ride, _roll, _braking, _strut, _adjuster):
        s = builder(results, data)
        if s is not None:
            sections.append(s)
    sections.append(_solver(results))
    if result_dir is not None:
        s = _sweeps(Path(result_dir), warn or (lambda reason: None))
        if s is not None:
            sections.append(s)
    sections = [s for s in sections if s is not None and s.blocks]
    nt = nf = 0
    for s in sections:
        for b in s.blocks:
            if isinstance(b, Table):
                nt += 1
                b.number = nt
            elif isinstance(b, Figure):
                nf += 1
                b.number = nf
    return Document(title, [], sections)


# -- the sections ----------------------------------------------------------------------
def _summary(results, data, n_pass) -> Section:
    t = results["targets"]
    ok = results["status"] == "optimal" and n_pass == len(t)
    s = Section("summary", "Summary")
    n = results["solver"]
    how = n.get("message", "")
    verdict = (f"{n_pass} of {len(t)} targets verified as met "
               f"({'every target met' if ok else 'NOT every target met'})")
    if status_label(results) == "analysed":
        s.blocks.append(f"Status: analysed — the design as given, not optimised — "
                        f"{verdict}.")
    else:
        missed = results.get("soft_targets_missed") or []
        status = results["status"] + (f" — a compromise: {', '.join(missed)} not met at "
                                      "the converged solution" if missed else "")
        s.blocks.append(
            f"Status: {status} — {verdict}. Solver: "
            f"{n.get('iterations')} iterations in {fmt(n.get('time_s'), 3)} s ({how}).")
    rows, cls = [], []
    for x in t:
        rows.append([x["name"], _goal(x), fmt(x["verified"]), x["unit"],
                     PASS if x["pass"] else FAIL])
        cls.append("pass" if x["pass"] else "fail")
    if rows:
        s.blocks.append(Table("Every target: verified value against its goal",
                              ["target", "goal", "verified", "unit", "result"], rows,
                              [False, True, True, False, False], cls))
    moves = sorted(results["variables"], key=lambda v: -abs(v["optimised"] - v["baseline"])
                   / max(v["upper"] - v["lower"], 1e-12))[:6]
    if moves:
        s.blocks.append("Largest changes (share of each variable's range): " + "; ".join(
            f"{v['name']} {fmt(v['baseline'])} → {fmt(v['optimised'])}"
            + ("" if v["unit"] in ("-", "") else f" {v['unit']}")
            for v in moves) + ".")
    for w in results.get("warnings", []):
        s.blocks.append(f"Warning: {w}")
    for w in data.get("notes", []):
        s.blocks.append(f"Note: {w}")
    return s


def _choices(results) -> Table | None:
    c = results.get("choices")
    if not c:
        return None
    rows = []
    for k, o in enumerate(c["options"]):
        met = sum(bool(t["pass"]) for t in o["targets"].values())
        rows.append([str(v) for v in o["values"].values()] + [
            o["status"], f"{met}/{len(o['targets'])}", fmt(o["objective"]),
            "chosen" if k == c["chosen"] else ""])
    return Table(f"Alternatives ([[choose]]), one solve each; the rule: {c['rule']}",
                 list(c["keys"]) + ["status", "targets met", "objective", ""], rows,
                 [False] * len(c["keys"]) + [False, True, True, False],
                 ["" if k == c["chosen"] else "" for k in range(len(rows))])


def _variables(results) -> Section | None:
    v = results["variables"]
    if not v:
        return None
    rows = [[x["name"], x["unit"], fmt(x["baseline"]), fmt(x["optimised"]),
             signed(x["optimised"] - x["baseline"]), fmt(x["lower"]), fmt(x["upper"]),
             "active" if x.get("active") else ""] for x in v]
    return Section("variables", "Decision variables", [
        "Hardpoint coordinates are ISO 8855 (x forward, y left, z up), mm. A variable is "
        "active when it ends at one of its bounds.",
        Table("Decision variables: before → after, with bounds",
              ["variable", "unit", "baseline", "optimised", "change", "lower", "upper",
               "bound"], rows, [False, False, True, True, True, True, True, False])]
        + ([_choices(results)] if _choices(results) else []))


def _targets(results, data) -> Section | None:
    t = results["targets"]
    if not t:
        return None
    base = data.get("baseline_quantities", {})
    rows, cls = [], []
    for x in t:
        b = base.get(x["quantity"]) if not x.get("over_travel_mm") else None
        rows.append([x["name"], _where(x), _goal(x), fmt(b), fmt(x["predicted"]),
                     fmt(x["verified"]), x["unit"], PASS if x["pass"] else FAIL,
                     {True: "yes", False: "NO"}.get(x["agrees"],
                                                    "not independently verified")])
        cls.append("pass" if x["pass"] else "fail")
    blocks = [
        "Baseline: the design as given, verified the same way (design-position targets). "
        "Predicted: the NLP's value at its optimum (condensed models, the NLP's stations). "
        "Verified: the independent evaluation of the written design (continuation solver "
        "at dense stations, time-domain simulations); a target over travel shows its "
        "worst station. 'Agrees' flags predicted and verified values more than 1 % of "
        "the quantity's scale apart; 'not independently verified': the verification "
        "evaluates the NLP's own expression on the written design, so agreement would "
        "follow by construction.",
        Table("Targets: predicted vs verified vs tolerance",
              ["target", "where", "goal", "baseline", "predicted", "verified",
               "unit", "result", "agrees"], rows,
              [False, False, True, True, True, True, False, False, False], cls)]
    msgs = [f"{x['name']}: {x['message']}" for x in t if x.get("message")]
    blocks += msgs
    blocks += [f"{x['name']}: not met at the converged solution; limited by "
               + ", ".join(f"{m['name']} ({m['bound']}, {fmt(100 * m['share'], 3)} %)"
                           for m in x["limited_by"]) + "."
               for x in t if x.get("limited_by")]
    return Section("targets", "Targets", blocks)


def _hardpoints(data) -> Section | None:
    if not data.get("axles"):
        return None
    s = Section("hardpoints", "Hardpoints")
    s.blocks.append("ISO 8855 coordinates in mm (x forward, y left, z up) of the described "
                    "corner; the other side is its mirror image. Move = optimised − baseline.")
    for axle, a in data.get("axles", {}).items():
        rows = []
        for name, b in a["points"]["baseline"].items():
            o = a["points"]["optimised"][name]
            d = [o[i] - b[i] for i in range(3)]
            rows.append([name] + [fmt_mm(c) for c in b] + [fmt_mm(c) for c in o]
                        + [fmt_mm(c) for c in d] + [fmt_mm(math.sqrt(sum(c * c for c in d)))])
        s.blocks.append(Table(
            f"{axle} axle — {a['name']} ({a['type']}, {a['side']} corner): hardpoints, mm",
            ["point", "x", "y", "z", "x opt", "y opt", "z opt", "Δx", "Δy", "Δz", "|Δ|"],
            rows, [False] + [True] * 10))
    return s


def _geometry(data) -> Section:
    if not data.get("axles"):
        return None
    s = Section("geometry", "Geometry drawings")
    for axle, a in data.get("axles", {}).items():
        s.blocks.append(Figure(f"geometry_{axle}",
                               f"{axle} axle ({a['type']}): front, side and top views and a "
                               f"3D view, baseline (grey, dashed) and optimised (blue) "
                               f"overlaid; the grey line is the ground, the thin outline the "
                               f"tyre (a sketch: drawn upright, without toe).",
                               partial(F.geometry, a)))
    return s


def _bands(results, axle) -> dict:
    """Target bands of an axle's kinematic targets, by metric."""
    out: dict = {}
    for t in results["targets"]:
        q = t["quantity"]
        if "@" in q or not q.startswith(axle + "."):
            continue
        col = q.split(".", 1)[1]
        band = target_kind(t["kind"]).record_band(t["goal"], t.get("tolerance"))
        if band is None:
            continue
        lo, hi = band
        o = t.get("over_travel_mm") or [0.0, 0.0]
        out.setdefault(col, []).append((o[0], o[1], lo, hi, "target"))
    return out


def _kinematics(results, data) -> Section:
    if not data.get("axles"):
        return None
    s = Section("kinematics", "Kinematic curves")
    s.blocks.append("Per corner over wheel travel (both wheels together), body roll and "
                    "rack travel; baseline grey dashed, optimised blue, target bands "
                    "shaded green (a square with bars: a target at the design position).")
    what = {"travel": "wheel travel", "roll": "body roll", "rack": "rack travel"}
    for axle, a in data.get("axles", {}).items():
        bands = _bands(results, axle)
        for kind, curves in a["sweeps"].items():
            b = bands if kind == "travel" else {}
            s.blocks.append(Figure(
                f"kin_{axle}_{kind}", f"{axle} axle: metrics vs {what[kind]}",
                partial(F.kinematics, curves, kind, b)))
    return s


def _q(results, name):
    return results.get("quantities", {}).get(name)


def _qrows(results, data, names_units) -> list[list[str]]:
    base = data.get("baseline_quantities", {})
    return [[label, fmt(base.get(n)), fmt(_q(results, n)), unit]
            for n, label, unit in names_units if _q(results, n) is not None]


def _ride(results, data) -> Section | None:
    r = data.get("ride")
    if not r:
        return None
    s = Section("ride", "Ride")
    rows = [["ISO 2631-1 Wk-weighted RMS at the driver (spectral)",
             fmt(r["weighted_rms_m_s2"]["baseline"]), fmt(r["weighted_rms_m_s2"]["optimised"]),
             "m/s²"],
            ["ISO 2631-1 comfort", r["comfort"]["baseline"], r["comfort"]["optimised"], ""]]
    v = _q(results, "ride.weighted_rms_m_s2")
    s.blocks.append(f"At {fmt(r['speed_kmh'])} km/h on the study's ISO 8608 road. The "
                    f"verification's time-domain run on a random road gives "
                    f"{fmt(v)} m/s² for the optimised design.")
    for a in ("front", "rear"):
        for q, lab, u in ((f"{a}.ride_frequency_hz", f"{a} ride frequency", "Hz"),
                          (f"{a}.damping_ratio", f"{a} damping ratio", "-")):
            if _q(results, q) is not None:
                rows.append([lab, fmt(data.get("baseline_quantities", {}).get(q)),
                             fmt(_q(results, q)), u])
    s.blocks.append(Table("Ride comfort and frequencies (baseline, optimised)",
                          ["quantity", "baseline", "optimised", "unit"], rows,
                          [False, True, True, False]))
    mrows = []
    for mb, mo in zip(r["modes"]["baseline"], r["modes"]["optimised"]):
        mrows.append([mo["kind"], fmt(mb["frequency_hz"]), fmt(mo["frequency_hz"]),
                      fmt(mb["damping_ratio"], 3), fmt(mo["damping_ratio"], 3)])
    s.blocks.append(Table("Full-car modes: natural frequency [Hz] and damping ratio [-]",
                          ["mode", "f baseline [Hz]", "f optimised [Hz]", "ζ baseline",
                           "ζ optimised"], mrows, [False, True, True, True, True]))
    s.blocks.append(Figure("ride_frf", "Frequency responses to one wheel track (left) at "
                           "the study speed: magnitudes per metre of road height.",
                           partial(F.ride_frf, r)))
    if r.get("bump"):
        s.blocks.append(Figure("ride_bump", "Response to the study's speed bump.",
                               partial(F.ride_bump, r["bump"])))
    return s


def _roll(results, data) -> Section | None:
    r = data.get("roll")
    rows = _qrows(results, data, (("roll_gradient_deg_per_g", "roll gradient", "deg/g"),
                            ("lltd_front", "front lateral load transfer (LLTD)", "-"),
                            ("front.roll_stiffness_N_m_per_deg", "front roll stiffness",
                             "N m/deg"),
                            ("rear.roll_stiffness_N_m_per_deg", "rear roll stiffness",
                             "N m/deg"),
                            ("pitch_gradient_braking_deg_per_g", "pitch gradient, braking",
                             "deg/g"),
                            ("pitch_gradient_traction_deg_per_g", "pitch gradient, traction",
                             "deg/g")))
    if not r:                      # the ramp needs both axles: no roll model without it
        return None
    s = Section("roll", "Roll and pitch")
    rb, ro = r["ramp"]["baseline"], r["ramp"]["optimised"]
    if _q(results, "roll_gradient_deg_per_g") is None:    # else the same numbers (verified)
        rows.append(["roll gradient (roll ramp)", fmt(rb["roll_gradient_deg_per_g"]),
                     fmt(ro["roll_gradient_deg_per_g"]), "deg/g"])
    if _q(results, "lltd_front") is None:
        rows.append(["front lateral load transfer (roll ramp)", fmt(rb["lltd_front"]),
                     fmt(ro["lltd_front"]), "-"])
    s.blocks.append("Roll gradient and load transfer as verified: the quasi-static "
                    "lateral-acceleration ramp on the re-solved kinematics, drawn below.")
    s.blocks.append(Table("Roll and pitch (verified values)",
                          ["quantity", "baseline", "optimised", "unit"], rows,
                          [False, True, True, False]))
    if r:
        s.blocks.append(Figure("roll_ramp", "The quasi-static lateral-acceleration ramp on "
                               "the re-solved kinematics (a left-hand turn: the outer "
                               "wheels are the right-hand ones).",
                               partial(F.roll_ramp, r)))
    return s


def _braking(results, data) -> Section | None:
    b = data.get("braking")
    if not b:
        return None
    s = Section("braking", "Braking")
    rows = [["front share of the braking force", fmt(b["share"]["baseline"]),
             fmt(b["share"]["optimised"]), "-"],
            ["stopping distance (stop simulation)", fmt(b["stop"]["baseline"]["stop_distance_m"]),
             fmt(b["stop"]["optimised"]["stop_distance_m"]), "m"],
            ["first axle to lock", b["stop"]["baseline"]["first_lock"] or "none",
             b["stop"]["optimised"]["first_lock"] or "none", ""]]
    for q, lab, u in (("braking.max_decel_g", "deceleration before the first lock", "g"),
                      ("braking.front_lock_margin", "front-locks-first margin", "-"),
                      ("braking.distance_m", "braking distance (verified)", "m"),
                      ("braking.mfdd_m_per_s2", "mean fully developed deceleration", "m/s²")):
        if _q(results, q) is not None:
            rows.append([lab, fmt(data.get("baseline_quantities", {}).get(q)),
                         fmt(_q(results, q)), u])
    s.blocks.append(f"A stop from {fmt(b['speed_kmh'])} km/h at μ = {fmt(b['mu'])}, load "
                    f"state {b['state']} ({fmt(b['mass_kg'])} kg).")
    s.blocks.append(Table("Braking: baseline and optimised", ["quantity", "baseline",
                                                              "optimised", "unit"], rows,
                          [False, True, True, False]))
    s.blocks.append(Figure("braking_parabola", "Ideal braking parabola with the bias lines "
                           "of both designs and the front/rear lock lines: below the "
                           "parabola the front axle locks first where the bias line meets "
                           "a front lock line first.", partial(F.braking_parabola, b)))
    s.blocks.append(Figure("braking_stop", "The simulated stop (load transfer, tyre slip, "
                           "brake lag).", partial(F.braking_stop, b)))
    return s


def _strut(results, data) -> Section | None:
    st = data.get("strut")
    if not st:
        return None
    s = Section("strut", "Strut side load")
    axle = st["axle"]
    z = st["travel_mm"]
    i0 = min(range(len(z)), key=lambda i: abs(z[i]))
    rows = []
    for c in st["cases"]:
        b, o = st["side_load_N"]["baseline"][c], st["side_load_N"]["optimised"][c]
        rows.append([c, fmt(b[i0]), fmt(o[i0]), fmt(max(v for v in b if v is not None)),
                     fmt(max(v for v in o if v is not None))])
    s.blocks.append(Table(f"{axle} top-mount side load per load case [N]: at the design "
                          f"position and the largest over {z[0]:g} to {z[-1]:g} mm",
                          ["load case", "design, baseline", "design, optimised",
                           "largest, baseline", "largest, optimised"], rows,
                          [False, True, True, True, True]))
    s.blocks.append(Figure("strut_travel", "Side load over wheel travel per load case "
                           "(dashed: baseline).", partial(F.strut_travel, st)))
    s.blocks.append(Figure("strut_inclination", "Side load at the design position against "
                           f"the spring-axis inclination (optimised geometry, upper-seat "
                           f"offset {fmt(st['inclination']['offset_mm'])} mm).",
                           partial(F.strut_inclination, st)))
    return s


ADJ_ROWS = (("efficiency_raise", "screw efficiency raising", "-"),
            ("self_locking_margin_deg", "self-locking margin", "deg"),
            ("lead_angle_deg", "lead angle", "deg"), ("load_N", "axial load", "N"),
            ("screw_torque_N_m", "screw torque", "N m"),
            ("motor_torque_N_m", "torque at the motor", "N m"),
            ("lift_speed_mm_per_s", "lift speed", "mm/s"),
            ("running_current_A", "running current", "A"),
            ("lift_time_s", "lift time", "s"), ("peak_current_A", "peak current", "A"),
            ("mean_power_W", "mean power", "W"), ("energy_J", "energy", "J"))


def _adjuster(results, data) -> Section | None:
    a = data.get("adjuster")
    if not a:
        return None
    s = Section("adjuster", "Ride-height adjuster")
    rows = [[lab, fmt(a["model"]["baseline"].get(k)), fmt(a["model"]["optimised"].get(k)),
             fmt(_q(results, f"adjuster.{k}")), u] for k, lab, u in ADJ_ROWS
            if a["model"]["optimised"].get(k) is not None or _q(results, f"adjuster.{k}")
            is not None]
    s.blocks.append(f"Screw type: {a['kind']}. Closed form (the NLP's model: the load at "
                    "the start of the lift held constant) for both designs, and the "
                    "verified value for the optimised one (the thread force balance; the "
                    "lift simulated with the load over the lift from the re-solved corner, "
                    "the screw torque at each instant and the supply's current limit).")
    s.blocks.append(Table("Height adjuster: screw and motor", ["quantity", "baseline",
                                                               "optimised", "verified",
                                                               "unit"], rows,
                          [False, True, True, True, False]))
    s.blocks.append(Figure("adjuster_lift", "Simulated lift from rest at the supply voltage "
                           "(the verification model), with the screw's load over the lift.",
                           partial(F.adjuster_lift, a)))
    return s


def _solver(results) -> Section:
    n = results["solver"]
    s = Section("solver", "Solver history")
    rows = [["status", status_label(results)], ["message", str(n.get("message", ""))],
            ["iterations", str(n.get("iterations"))], ["time", f"{fmt(n.get('time_s'), 3)} s"],
            ["objective", fmt(n.get("objective"))], ["starts", str(n.get("starts", 1))]]
    s.blocks.append(Table("Solver", ["item", "value"], rows, [False, False]))
    for c in results.get("conflicts") or []:
        s.blocks.append(f"Conflict: {c}")
    if n.get("history"):
        s.blocks.append(Figure("solver_history", "IPOPT: objective and infeasibility per "
                               "iteration.", partial(F.solver_history, n["history"])))
    return s


MAX_PLOT_BYTES = 32 << 20           # one sweep plot (a 3025-point Pareto SVG: ~2 MB)
MAX_INDEX_BYTES = 4 << 20
PLOT_SUFFIX = {"svg": ".svg", "pdf": ".pdf"}


class PlotRefused(ValueError):
    """A sweep plot the report does not embed (the reason is the message)."""


def _plot_file(where: Path, name, fmt: str) -> bytes:
    """The bytes of a plot the sweep wrote: a plain file name in its folder (no path,
    no link), a regular file, of the format's suffix and at most MAX_PLOT_BYTES."""
    if not isinstance(name, str) or not name or name in (".", "..") or "/" in name \
            or "\\" in name or "\0" in name or os.path.isabs(name):
        raise PlotRefused(f"{fmt} file {str(name)[:80]!r} is not a file name in the "
                          f"sweep's folder")
    if not name.lower().endswith(PLOT_SUFFIX[fmt]):
        raise PlotRefused(f"{fmt} file {name[:80]!r} does not end in {PLOT_SUFFIX[fmt]}")
    path = where / name
    try:
        st = os.lstat(path)
        if not stat.S_ISREG(st.st_mode):
            raise PlotRefused(f"{name[:80]!r} is not a regular file")
        if st.st_size > MAX_PLOT_BYTES:
            raise PlotRefused(f"{name[:80]!r} is {st.st_size} bytes, over the limit of "
                              f"{MAX_PLOT_BYTES}")
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0)
                     | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as f:
            if not stat.S_ISREG(os.fstat(f.fileno()).st_mode):   # swapped meanwhile
                raise PlotRefused(f"{name[:80]!r} is not a regular file")
            return f.read(MAX_PLOT_BYTES + 1)[:MAX_PLOT_BYTES]
    except OSError as err:
        raise PlotRefused(f"{name[:80]!r} cannot be read: {err.strerror or err}") from None


def _svg_image(blob: bytes, name: str) -> str:
    """The SVG as an <img> with a data URI: a browser runs no script of an SVG image and
    fetches nothing for it, so a hostile plot cannot act in the report."""
    import base64
    import xml.etree.ElementTree as ET

    try:
        root = ET.fromstring(blob)
    except (ET.ParseError, ValueError, RecursionError) as err:
        raise PlotRefused(f"{name[:80]!r} is not SVG ({str(err)[:80]})") from None
    if root.tag not in ("svg", "{http://www.w3.org/2000/svg}svg"):
        raise PlotRefused(f"{name[:80]!r} is not SVG (its root is {root.tag[:40]!r})")
    data = base64.b64encode(blob).decode("ascii")
    return f'<img class="sweep" alt="" src="data:image/svg+xml;base64,{data}">'


def _pdf_page(blob: bytes, name: str) -> bytes:
    import io

    from pypdf import PdfReader

    try:
        box = PdfReader(io.BytesIO(blob)).pages[0].mediabox
        if not (float(box.width) > 0 and float(box.height) > 0):
            raise ValueError("an empty page")
    except Exception as err:             # pypdf's errors are many: any is "not a PDF"
        raise PlotRefused(f"{name[:80]!r} is not a one-page PDF "
                          f"({str(err).splitlines()[0][:80] if str(err) else type(err).__name__})"
                          ) from None
    return blob


def _sweeps(folder: Path, warn: Callable[[str], None]) -> Section | None:
    """The plots of ``suspopt sweep`` on the same study: its ``plots.json`` in the
    result folder or in the sweep's default folder beside it (``<name>_sweep``),
    ``{"plots": [{"title": ..., "files": {"svg": ..., "pdf": ...}}]}`` (plain file
    names in that folder: the SVG for the HTML, the PDF for the PDF), embedded as the
    last section. Only files the sweep wrote are read (see :func:`_plot_file`); a plot
    that cannot be embedded is left out with ``warn(reason)``."""
    for where in (folder, folder.parent / f"{folder.name}_sweep"):
        index = where / SWEEP_INDEX
        if os.path.lexists(index):
            break
    else:
        return None
    try:
        st = os.lstat(index)
        if not stat.S_ISREG(st.st_mode) or st.st_size > MAX_INDEX_BYTES:
            raise ValueError("not a regular file of at most 4 MiB")
        doc = json.loads(index.read_bytes())
        plots = doc.get("plots") if isinstance(doc, dict) else None
        if not isinstance(plots, list):
            raise ValueError("no list of plots")
    except (OSError, ValueError, RecursionError) as err:
        warn(f"{index}: the sweep plots are left out: not a plot index "
             f"({str(err).splitlines()[0][:100] if str(err) else type(err).__name__})")
        return None
    where = Path(os.path.realpath(where))
    s = Section("sweeps", "Sweeps")
    for k, p in enumerate(plots):
        try:
            if not isinstance(p, dict) or not isinstance(p.get("files", {}), dict):
                raise PlotRefused("not a plot entry")
            files = p.get("files", {})
            svg = _svg_image(_plot_file(where, files["svg"], "svg"), files["svg"]) \
                if files.get("svg") is not None else None
            pdf = _pdf_page(_plot_file(where, files["pdf"], "pdf"), files["pdf"]) \
                if files.get("pdf") is not None else None
            caption = p.get("caption") or f"Sweep: {p.get('title', '')}."
            if not isinstance(caption, str):
                raise PlotRefused("its caption is not text")
        except PlotRefused as err:
            warn(f"{index}: plots[{k}]: left out: {err}")
            continue
        s.blocks.append(Figure(f"sweep_{k}", caption, svg=svg, pdf=pdf))
    return s
