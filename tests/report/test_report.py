"""Design reports: every example study's HTML and PDF hold the sections its models call
for (and no others), with the numbers of its results.json; the PDF's figures are
vector; `suspopt report` rebuilds the same report from the stored results without
solving; the full-vehicle study meets its targets, every kind of variable in one NLP."""

import json
import math
import re
import shutil
import tomllib
from html.parser import HTMLParser

import pytest
from pypdf import PdfReader

from conftest import ROOT
from suspopt.cli.main import main

STUDIES = sorted(p.name for p in (ROOT / "studies").glob("*.toml"))
TITLES = {"summary": "Summary", "variables": "Decision variables", "targets": "Targets",
          "hardpoints": "Hardpoints", "geometry": "Geometry drawings",
          "kinematics": "Kinematic curves", "kc_summary": "K&C summary at the design position",
          "steering": "Steering", "kc": "Kinematics and compliance",
          "ride": "Ride", "roll": "Roll and pitch", "handling": "Handling",
          "braking": "Braking",
          "strut": "Strut side load", "member_loads": "Member loads",
          "adjuster": "Ride-height adjuster", "solver": "Solver history"}
NUMBER = re.compile(r"[-−+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _bushed(axle: dict) -> bool:
    """The study's axle table or its corner file gives a bushing."""
    if axle.get("bushings"):
        return True
    hp = axle.get("hardpoints")
    return hp is not None and "bushings" in tomllib.loads(
        (ROOT / "studies" / hp).read_text())


def expected_sections(name) -> list[str]:
    """From the study file alone: which models it uses."""
    spec = tomllib.loads((ROOT / "studies" / name).read_text())
    axles = spec.get("axle", {})
    out = ["summary"]
    out += ["variables"] if spec.get("variables") else []
    out += ["targets"] if spec.get("targets") else []
    out += ["hardpoints", "geometry", "kinematics", "kc_summary"] if axles else []
    front = axles.get("front", {}).get("hardpoints")      # a steered front: its rack
    out += ["steering"] if front and tomllib.loads((ROOT / "studies" / front).read_text())[
        "suspension"]["type"] not in ("trailing_arm", "semi_trailing_arm", "twist_beam") else []
    out += ["kc"] if any(_bushed(a) for a in axles.values()) else []
    out += ["ride"] if "ride" in spec else []
    out += ["roll"] if {"front", "rear"} <= set(axles) and all(
        "spring_rate_N_per_mm" in a for a in axles.values()) else []
    out += ["handling"] if {"front", "rear"} <= set(axles) and all(
        "tyre" in a for a in axles.values()) else []
    out += ["braking"] if "braking" in spec else []
    out += ["strut"] if "strut" in spec else []
    out += ["member_loads"] if spec.get("load_cases") and axles else []
    out += ["adjuster"] if "adjuster" in spec else []
    return out + ["solver"]


class Html(HTMLParser):
    """Sections (id, heading), table rows (cells) by table caption, figures, and every
    attribute that could fetch something."""

    def __init__(self):
        super().__init__()
        self.sections, self.tables, self.figures, self.fetches = [], {}, [], []
        self._stack, self._text, self._row, self._caption = [], "", None, None
        self.tags = set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.add(tag)
        if tag == "section":
            self.sections.append([a.get("id"), None])
        for k in ("src", "href"):
            if k in a and not a[k].startswith("#"):
                self.fetches.append(a[k])
        if tag in ("h2", "caption", "td", "th", "figcaption"):
            self._text = ""
        if tag == "tr":
            self._row = []
        self._stack.append(tag)

    def handle_endtag(self, tag):
        if tag == "h2" and self.sections and self.sections[-1][1] is None:
            self.sections[-1][1] = self._text.strip()
        elif tag == "caption":
            self._caption = self._text.strip()
            self.tables[self._caption] = []
        elif tag in ("td", "th") and self._row is not None:
            self._row.append(self._text.strip())
        elif tag == "tr" and self._row is not None and self._caption:
            self.tables[self._caption].append(self._row)
            self._row = None
        elif tag == "figcaption":
            self.figures.append(self._text.strip())
        if self._stack:
            self._stack.pop()

    def handle_data(self, data):
        self._text += data


def parse(html: str) -> Html:
    p = Html()
    p.feed(html)
    return p


def table(p: Html, prefix: str) -> list[list[str]]:
    caption = next(c for c in p.tables if re.sub(r"^Table \d+: ", "", c).startswith(prefix))
    return p.tables[caption]


def close(text: str, value: float, rel: float = 6e-4) -> bool:
    """A table cell (4 significant digits) shows ``value``."""
    try:
        shown = float(text.replace("−", "-"))
    except ValueError:
        return False
    return abs(shown - value) <= rel * abs(value) + 1e-6


@pytest.fixture(scope="module")
def reports(example_run):
    return {name: example_run(name) for name in STUDIES}


@pytest.mark.parametrize("name", STUDIES)
def test_html_has_its_sections_and_the_results_numbers(reports, name):
    code, doc, out = reports[name]
    html = (out / "report.html").read_text()
    p = parse(html)
    want = expected_sections(name)
    assert [s[0] for s in p.sections] == want
    assert [re.sub(r"^\d+\. ", "", s[1]) for s in p.sections] == [TITLES[k] for k in want]
    # self-contained: no fetches, no scripts or style sheets from elsewhere
    assert p.fetches == [] and not {"link", "script", "img", "iframe"} & p.tags
    assert not re.search(r"url\((?!#)", html)      # only in-document references
    # the title block
    assert doc["study_sha256"] in html and doc["suspopt_version"] in html
    # every target: its predicted and verified value and its verdict
    rows = {r[0]: r for r in table(p, "Targets: predicted vs verified")[1:]} \
        if doc["targets"] else {}
    for t in doc["targets"]:
        r = rows[t["name"]]
        for key, col in (("predicted", 4), ("verified", 5)):
            if t[key] is None:
                assert r[col] == "—"
            else:
                assert close(r[col], t[key]), (t["name"], key, r[col], t[key])
        assert r[7] == ("pass" if t["pass"] else "FAIL")
    if doc["variables"]:
        rows = {r[0]: r for r in table(p, "Decision variables")[1:]}
        for v in doc["variables"]:
            assert close(rows[v["name"]][2], v["baseline"]) or v["baseline"] == 0
            assert close(rows[v["name"]][3], v["optimised"], 6e-4) or \
                abs(v["optimised"]) < 1e-3, (v, rows[v["name"]])
            assert (rows[v["name"]][7] == "active") == v["active"]
    # figures numbered in order, each an inline SVG
    nums = [int(re.match(r"Figure (\d+):", f).group(1)) for f in p.figures]
    assert nums == list(range(1, len(nums) + 1))
    assert html.count("<svg") == len(nums) and len(nums) >= (3 if "geometry" in want else 1)


def _xobjects_have_images(res) -> bool:
    xo = res.get("/XObject") if res else None
    for ref in (xo or {}).values():
        x = ref.get_object()
        if x.get("/Subtype") == "/Image":
            return True
        if x.get("/Subtype") == "/Form" and _xobjects_have_images(x.get("/Resources")):
            return True
    return False


@pytest.mark.parametrize("name", STUDIES)
def test_pdf_opens_with_sections_numbers_and_vector_figures(reports, name):
    code, doc, out = reports[name]
    reader = PdfReader(out / "report.pdf")
    assert len(reader.pages) >= 2
    text = "\n".join(page.extract_text() for page in reader.pages)
    flat = " ".join(text.split())
    for k in expected_sections(name):
        assert TITLES[k] in flat, k
    if "ride" not in expected_sections(name):
        assert "ISO 2631" not in flat
    numbers = [float(m.replace("−", "-")) for m in NUMBER.findall(text)]
    for t in doc["targets"]:
        assert t["name"][:30] in flat or t["name"][:20] in flat, t["name"]
        v = t["verified"]
        if v is not None:
            assert any(abs(x - v) <= 6e-4 * abs(v) + 1e-6 for x in numbers), (t["name"], v)
    # every figure is on the page as vector paths: no raster image anywhere
    n_fig = len(re.findall(r"Figure \d+:", flat))
    assert n_fig >= 1
    for page in reader.pages:
        assert not _xobjects_have_images(page.get("/Resources"))
        assert list(page.images) == []
    # a figure's page carries its drawing: many path operators in its content streams
    # (the page's own and the figures' forms it paints)
    def forms(page):
        xo = (page.get("/Resources") or {}).get("/XObject") or {}
        return [x.get_object() for x in xo.values()
                if x.get_object().get("/Subtype") == "/Form"]
    ops = sum(page.get_contents().get_data().count(b" l\n")
              + sum(f.get_data().count(b" l\n") for f in forms(page))
              for page in reader.pages)
    assert ops > 200 * n_fig


def test_regenerating_from_stored_results_needs_no_solver(reports, tmp_path, monkeypatch):
    """The report rebuilt by `suspopt report` (IPOPT and the study runner made to
    raise) is the one `suspopt run` wrote: the same HTML, the same PDF text. (`run`
    draws its report from the same two JSON documents.)"""
    code, doc, out = reports["minicar_rates.toml"]
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    (copy / "report.html").unlink()
    (copy / "report.pdf").unlink()
    import casadi

    import suspopt.optimise.nlp as nlp
    import suspopt.report.render as render
    import suspopt.study.runner as runner

    render._DRAWN.clear()              # every figure drawn anew from the stored data

    def boom(*a, **k):
        raise AssertionError("the report solved something")
    monkeypatch.setattr(casadi, "nlpsol", boom)
    monkeypatch.setattr(nlp, "solve", boom)
    monkeypatch.setattr(runner, "evaluate", boom)
    assert main(["report", str(copy), "--quiet"]) == 0
    assert (copy / "report.html").read_text() == (out / "report.html").read_text()
    a, b = PdfReader(copy / "report.pdf"), PdfReader(out / "report.pdf")
    assert [p.extract_text() for p in a.pages] == [p.extract_text() for p in b.pages]
    (copy / "report.html").unlink()
    (copy / "report.pdf").unlink()
    assert main(["report", str(copy), "--html", "--quiet"]) == 0
    assert (copy / "report.html").is_file() and not (copy / "report.pdf").exists()


def test_sweep_plots_are_embedded_when_the_folder_has_them(reports, tmp_path):
    """The hook for `suspopt sweep`: its plots.json beside the result folder (the sweep's
    default <name>_sweep) puts its plots, vector in both formats, in the last section."""
    code, doc, out = reports["minicar_front_kinematics.toml"]
    copy = tmp_path / "minicar_front_kinematics"
    shutil.copytree(out, copy)
    sweep = ROOT / "studies" / "minicar_front_kinematics_sweep.toml"
    text = sweep.read_text().replace('"../hardpoints/', f'"{ROOT}/hardpoints/')
    (tmp_path / "s.toml").write_text(text)
    assert main(["sweep", str(tmp_path / "s.toml"), "--out", str(tmp_path / (copy.name + "_sweep")),
                 "--param", "targets.front.rc_height_mm.equal=72:76:4", "--workers", "1",
                 "--quiet"]) == 0
    plots = json.loads((tmp_path / (copy.name + "_sweep") / "plots.json").read_text())["plots"]
    assert main(["report", str(copy), "--quiet"]) == 0
    p = parse((copy / "report.html").read_text())
    assert p.sections[-1] == ["sweeps", f"{len(p.sections)}. Sweeps"]
    assert len([f for f in p.figures if "against" in f or "ensitivity" in f or "areto" in f]) \
        >= len(plots) - 1
    reader = PdfReader(copy / "report.pdf")
    text = " ".join(" ".join(pg.extract_text() for pg in reader.pages).split())
    assert "Sweeps" in text
    assert not any("/Image" in str(pg.get("/Resources", {}).get("/XObject", {})) for pg in
                   reader.pages)


@pytest.mark.parametrize("case", ["missing", "no_data", "garbage"])
def test_report_of_a_bad_folder_is_one_line_exit_2(tmp_path, capsys, reports, case):
    folder = tmp_path / "r"
    if case != "missing":
        folder.mkdir()
        (folder / "results.json").write_text("{" if case == "garbage" else "{}")
        if case == "garbage":
            (folder / "report_data.json").write_text("{}")
    assert main(["report", str(folder)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(folder) in err[0] and "Traceback" not in err[0], err
    assert not (folder / "report.html").exists() and not (folder / "report.pdf").exists()


# -- the full-vehicle study -------------------------------------------------------------
def test_full_vehicle_meets_every_target_with_every_kind_of_variable(reports):
    code, doc, out = reports["full_vehicle.toml"]
    assert code == 0 and doc["status"] == "optimal"
    assert all(t["pass"] for t in doc["targets"])
    names = [v["name"] for v in doc["variables"]]
    for kind in ("axle.front.hardpoints.", "axle.rear.hardpoints.", "spring_rate",
                 "damping_N_s_per_m", "arb_N_m_per_deg", "brakes.front_share",
                 "adjuster.", "axle.front.strut."):
        assert any(kind in n for n in names), kind
    kinds = {t["quantity"].split(".")[0] for t in doc["targets"]}
    assert {"front", "rear", "braking", "adjuster"} <= kinds
    assert any(t["quantity"] == "front.strut_side_load_N" for t in doc["targets"])
    # the brake split: front first up to mu_max in both load states means at least the
    # larger ideal share (b + h mu)/L plus the margin (unladen: 0.55 + 0.55/2.72043)
    share = next(v["optimised"] for v in doc["variables"] if v["name"] == "brakes.front_share")
    ideal = max(0.55 + 0.550 / 2.72043, 0.49 + 0.570 / 2.72043)
    assert share >= ideal + 0.01 - 1e-6


def test_full_vehicle_report_data_obeys_the_closed_forms(reports):
    """The stored ideal-braking parabola: F1 + F2 = mu m g, F1 = mu m g (b + h mu)/L."""
    code, doc, out = reports["full_vehicle.toml"]
    data = json.loads((out / "report_data.json").read_text())
    b = data["braking"]
    p = b["parabola"]
    m, g, ff, h, L = 1849.22, 9.80665, 0.55, 0.55, 2.72043   # standard gravity
    for mu, f1, f2 in zip(p["mu"], p["fx_front_N"], p["fx_rear_N"]):
        assert f1 + f2 == pytest.approx(mu * m * g, rel=1e-5, abs=1e-6)
        assert f1 == pytest.approx(mu * m * g * (ff + h * mu / L), rel=1e-5, abs=1e-6)
    # the stop trace ends at the distance the verification reported
    stop = b["stop"]["optimised"]
    assert stop["stop_distance_m"] == pytest.approx(
        doc["quantities"]["braking.distance_m"], rel=1e-6)
    assert math.isclose(stop["speed_kmh"][0], 100.0, rel_tol=1e-3)
    # the hardpoint moves of the report are the variables' moves
    z = data["axles"]["front"]["points"]
    moved = next(v for v in doc["variables"] if v["name"] == "axle.front.hardpoints.lca_front.z")
    assert z["optimised"]["lca_front"][2] - z["baseline"]["lca_front"][2] == pytest.approx(
        moved["optimised"] - moved["baseline"], abs=1e-3)
    assert z["optimised"]["lca_rear"][2] - z["baseline"]["lca_rear"][2] == pytest.approx(
        moved["optimised"] - moved["baseline"], abs=1e-3)


def test_alternatives_of_a_choose_study_are_tabled(reports):
    """height_adjuster's [[choose]]: one row per combination (the study file's product),
    the chosen one marked and meeting every target."""
    code, doc, out = reports["height_adjuster.toml"]
    spec = tomllib.loads((ROOT / "studies" / "height_adjuster.toml").read_text())
    n = math.prod(len(c["values"]) for c in spec["choose"])
    rows = table(parse((out / "report.html").read_text()), "Alternatives")[1:]
    assert len(rows) == n
    chosen = [r for r in rows if r[-1] == "chosen"]
    assert len(chosen) == 1
    met, total = chosen[0][-3].split("/")
    assert met == total == str(len(doc["targets"]))
