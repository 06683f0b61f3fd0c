"""A result folder is suspopt's and says what it holds: another study's results are not
replaced (without --force), an analyse run says "analysed", `--out` never writes
elsewhere, the report embeds only the sweep's own plots (as images: no script runs),
a long name lays out in the PDF, and a tampered folder is one line, exit 2.

One analyse run of a one-target study (module fixture) gives the folder the report
cases copy and tamper with.
"""

import json
import os
import re
import shutil

import pytest
from pypdf import PdfReader

from conftest import HP, ROOT, snapshot
from suspopt.cli.main import main

TINY = ('[study]\nname = "tiny"\nmode = "analyse"\n[axle.front]\nhardpoints = "{hp}"\n'
        '[[targets]]\nquantity = "front.kpi_deg"\nmax = 25.0\n')


def one_line(capsys, *patterns):
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for p in patterns:
        assert p in lines[0], err
    return lines[0]


def other_study_folder(folder, name="minicar_rates", study_file="/elsewhere/x.toml"):
    folder.mkdir(parents=True)
    (folder / "results.json").write_text(json.dumps(
        {"study": name, "status": "optimal", "study_sha256": "0" * 64,
         "hardpoint_files": {"front": "front_x_optimised.toml"}}))
    (folder / "report_data.json").write_text(json.dumps({"study_file": study_file}))
    (folder / "front_x_optimised.toml").write_text("# the other study's design\n")


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    base = tmp_path_factory.mktemp("tiny")
    study = base / "tiny.toml"
    study.write_text(TINY.format(hp=HP / "minicar_front.toml"))
    return study


@pytest.fixture(scope="module")
def analysed(tiny, tmp_path_factory):
    """The tiny study run (not quiet) with --force over another study's folder:
    (exit code, console output, the folder)."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("analysed") / "out"
    other_study_folder(out, name="someone_else")
    (out / "notes.txt").write_text("mine")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["run", str(tiny), "--out", str(out), "--force"])
    return code, buf.getvalue(), out


# -- item 8: another study's results ------------------------------------------------------
@pytest.mark.parametrize("case", ["same_name_other_file", "other_name", "not_a_result"])
def test_a_folder_of_another_study_is_not_replaced(tmp_path, capsys, case):
    """minicar_rates_sweep.toml shares its [study] name with minicar_rates.toml: its run
    into minicar_rates' folder is refused before any solving, the folder unchanged."""
    out = tmp_path / "reports" / "minicar_rates"
    if case == "not_a_result":
        out.mkdir(parents=True)
        (out / "results.json").write_text("[1, 2")
        pattern = "not a suspopt result"
    else:
        other_study_folder(out, name="minicar_rates" if case.startswith("same") else "x")
        pattern = "holds the results of another study"
    before = snapshot(tmp_path)
    assert main(["run", str(ROOT / "studies" / "minicar_rates_sweep.toml"), "--out",
                 str(out), "--quiet"]) == 2
    one_line(capsys, str(out), "--out", pattern, "--force")
    assert snapshot(tmp_path) == before


def test_force_replaces_it_and_an_analyse_run_says_analysed(analysed):
    code, console, out = analysed
    assert code == 0
    doc = json.loads((out / "results.json").read_text())
    assert doc["study"] == "tiny" and doc["mode"] == "analyse"
    assert doc["status"] == "optimal"           # the results.json contract (DESIGN.md)
    # the console's and the report's headers: analysed, never "optimal — 0 iterations"
    assert "tiny: analysed" in console and "0 iterations" not in console
    html = (out / "report.html").read_text()
    assert "Status: analysed" in html and "0 iterations" not in html
    assert re.search(r"<th>status</th><td class=\"pass\">analysed</td>", html)
    text = " ".join(p.extract_text() for p in PdfReader(out / "report.pdf").pages)
    assert "analysed" in text and "optimal" not in text.split("Contents")[0]
    # the other study's design is gone with its results; the user's notes stay
    names = sorted(os.listdir(out))
    assert "front_x_optimised.toml" not in names and (out / "notes.txt").read_text() == "mine"
    assert not any(n.startswith(".") for n in os.listdir(out.parent))


def test_the_same_study_replaces_its_own_results(analysed, tiny):
    """Checked before solving (the ResultFolder made), as the run does: its own folder is accepted
    (by name and study file), also with the study edited."""
    from suspopt.study.loader import load_study
    from suspopt.study.result_folder import ResultFolder

    _, _, out = analysed
    study = load_study(tiny)
    ResultFolder(study, out)                        # no InputError
    edited = tiny.parent / "tiny_copy.toml"         # same name, another file, other text
    edited.write_text(tiny.read_text() + "# edited\n")
    from suspopt.errors import InputError
    with pytest.raises(InputError, match="another study"):
        ResultFolder(load_study(edited), out)
    ResultFolder(load_study(edited), out, force=True)


# -- item 12: --out -------------------------------------------------------------------------
def test_dangling_out_link_is_refused(tmp_path, capsys, tiny, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "o").symlink_to(tmp_path / "nonexistent" / "zzz")
    assert main(["run", str(tiny), "--out", "o", "--quiet"]) == 2
    one_line(capsys, "o: --out: is a broken symbolic link")
    assert not (tmp_path / "nonexistent").exists()


def test_empty_out_is_refused(tmp_path, capsys, tiny, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(tiny), "--out", "", "--quiet"]) == 2
    one_line(capsys, "--out: empty folder name")
    assert os.listdir(tmp_path) == []


def test_overlong_out_name_is_one_line(tmp_path, capsys, tiny):
    out = tmp_path / ("a" * 300) / "b"
    assert main(["run", str(tiny), "--out", str(out), "--quiet"]) == 2
    one_line(capsys, "--out: a name in it is 300 bytes, over the limit")
    assert os.listdir(tmp_path) == []


# -- item 12: the sweep plots a report embeds ------------------------------------------------
SVG = ('<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">'
       '<script>alert(1)</script><rect width="5" height="5" onload="alert(2)"/></svg>')


@pytest.fixture
def folder(analysed, tmp_path):
    """A copy of the analysed result folder and its sweep folder beside it."""
    copy = tmp_path / "r"
    shutil.copytree(analysed[2], copy)
    (tmp_path / "r_sweep").mkdir()
    return copy


def sweep_index(folder, *plots):
    (folder.parent / "r_sweep" / "plots.json").write_text(
        json.dumps({"plots": [{"title": f"p{k}", "files": f} for k, f in enumerate(plots)]}))


def test_hostile_svg_is_an_image_and_runs_nothing(folder, capsys):
    (folder.parent / "r_sweep" / "p.svg").write_text(SVG)
    sweep_index(folder, {"svg": "p.svg"})
    assert main(["report", str(folder), "--html", "--quiet"]) == 0
    html = (folder / "report.html").read_text()
    assert "<script" not in html and "alert(" not in html and "onload" not in html
    assert html.count('src="data:image/svg+xml;base64,') == 1       # as an image
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("case", ["dotdot", "absolute", "missing", "garbage", "dev_zero",
                                  "fifo", "not_svg_suffix", "index_deep"])
def test_a_plot_the_sweep_did_not_write_is_refused(folder, capsys, tmp_path, case):
    """`suspopt report`: one line, exit 2, nothing written; `suspopt run`'s renderer:
    the plot left out with one warning (here called directly: the same function)."""
    secret = tmp_path / "secret.txt"
    secret.write_text("TOP SECRET")
    sweep = folder.parent / "r_sweep"
    name = {"dotdot": "../secret.txt", "absolute": str(secret), "missing": "gone.svg",
            "garbage": "g.svg", "dev_zero": "z.svg", "fifo": "f.svg",
            "not_svg_suffix": "secret.txt", "index_deep": None}[case]
    if case == "garbage":
        (sweep / "g.svg").write_bytes(os.urandom(3000))
    elif case == "dev_zero":
        (sweep / "z.svg").symlink_to("/dev/zero")
    elif case == "fifo":
        os.mkfifo(sweep / "f.svg")
    elif case == "not_svg_suffix":
        shutil.copy(secret, sweep / "secret.txt")
    if case == "index_deep":
        (sweep / "plots.json").write_text("[" * 100_000 + "]" * 100_000)
    else:
        sweep_index(folder, {"svg": name})
    before = snapshot(folder)
    assert main(["report", str(folder), "--html", "--quiet"]) == 2
    one_line(capsys, "plots.json")
    assert snapshot(folder) == before
    from suspopt.report.contents import load
    from suspopt.report.render import HTML, render
    results, data = load(folder)
    warned = []
    html = render(results, data, folder, (HTML,), warn=warned.append)[HTML].decode()
    assert len(warned) == 1 and "left out" in warned[0], warned
    assert "TOP SECRET" not in html and "Sweeps" not in html
    render(results, data, folder, (HTML,))          # as `suspopt run` calls it
    one_line(capsys, "suspopt: warning: ", "plots.json", "left out")


# -- item 12: long names in the PDF ----------------------------------------------------------
def test_a_5000_character_target_name_lays_out(analysed):
    from suspopt.report.contents import load
    from suspopt.report.render import PDF, render

    results, data = load(analysed[2])
    t = results.targets[0]
    results.targets += [t.model_copy(update={"name": "w" * 5000}),
                        t.model_copy(update={"name": " ".join(["word"] * 1000)})]
    results.description = "a long description " * 500
    blob = render(results, data, None, (PDF,))[PDF]
    import io
    text = " ".join(p.extract_text() for p in PdfReader(io.BytesIO(blob)).pages)
    assert "5000 characters; in full in results.json" in text


# -- item 12: a tampered result folder --------------------------------------------------------
def _set(doc, path, value):
    *head, last = path
    for k in head:
        doc = doc[k]
    doc[last] = value


TAMPER = {
    "solver_null": ("results.json", ["solver"], None, "solver"),
    "quantities_list": ("results.json", ["quantities"], [], "quantities"),
    "over_travel_one": ("results.json", ["targets", 0, "over_travel_mm"], [1],
                        "targets.0"),
    "targets_string": ("results.json", ["targets"], "a string", "targets"),
    "axles_string": ("report_data.json", ["axles"], "a string", "axles"),
    "point_short": ("report_data.json", ["axles", "front", "points", "baseline",
                                         "lca_front"], [1, 2], "axles.front"),
    "status_number": ("results.json", ["status"], 3, "status"),
}


@pytest.mark.parametrize("case", list(TAMPER) + ["deep", "not_an_object"])
def test_report_of_a_tampered_folder_is_one_line(folder, capsys, case):
    if case == "deep":
        name, key = "results.json", "nested too deep"
        (folder / name).write_text("[" * 100_000 + "]" * 100_000)
    elif case == "not_an_object":
        name, key = "report_data.json", "not a JSON object"
        (folder / name).write_text("[]")
    else:
        name, path, value, key = TAMPER[case]
        doc = json.loads((folder / name).read_text())
        _set(doc, path, value)
        (folder / name).write_text(json.dumps(doc))
    (folder / "report.html").unlink()
    before = snapshot(folder)
    assert main(["report", str(folder), "--quiet"]) == 2
    one_line(capsys, str(folder / name), key)
    assert snapshot(folder) == before
