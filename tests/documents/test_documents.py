"""The result folder's documents (suspopt.documents): results.json holds the run's own
records (DESIGN.md's fields), a model section is one registration (its model, the
study's producer, the report's builder), the report takes units from the document,
and a run's folder and a sweep's store are one kind of recorder.

One analyse run of a one-target study (module fixture) with a throw-away section
registered for the module's duration.
"""

import json

import pytest

from conftest import HP
from suspopt.documents.base import Document
from suspopt.documents.recorder import Recorder
from suspopt.documents.report_data import ReportData
from suspopt.documents.results import Results
from suspopt.documents.sections import SECTIONS, register

TINY = ('[study]\nname = "tiny"\nmode = "analyse"\n[axle.front]\nhardpoints = "{hp}"\n'
        '[[targets]]\nquantity = "front.kpi_deg"\nmax = 25.0\n')


class WheelCentre(Document):
    """The throw-away section's part: each design's wheel-centre height."""
    z_mm: dict[str, float]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """(the StudyResult, the folder) of the tiny study, recorded with the reports, a
    throw-away section registered: a producer, a builder, nothing else."""
    from suspopt.report.document import Section, Table
    from suspopt.report.render import HTML, render
    from suspopt.study.loader import load_study
    from suspopt.study.result_folder import ResultFolder
    from suspopt.study.runner import evaluate

    base = tmp_path_factory.mktemp("documents")
    study_file = base / "tiny.toml"
    study_file.write_text(TINY.format(hp=HP / "minicar_front.toml"))
    section = register("wheel_centre", WheelCentre)

    @section.producer
    def produce(ctxs, vals, problem, study):
        return {"z_mm": {d: float(ctx.hardpoints["front"].points["wheel_center"][2])
                         for d, ctx in ctxs.items()}}

    @section.builder
    def build(results, data, part):
        return Section("wheel_centre", "Wheel centre", [Table(
            "Wheel-centre height [mm]", ["design", "z"],
            [[d, f"{z:.2f}"] for d, z in part.z_mm.items()])])
    try:
        study = load_study(study_file)
        result = evaluate(study)
        folder = ResultFolder(study, base / "out",        # the HTML alone: quicker
                              render=lambda r, d, f: render(r, d, f, (HTML,)))
        folder.record(result)
        folder.close()
        yield result, base / "out", folder
    finally:
        del SECTIONS["wheel_centre"]


def test_results_json_holds_the_runs_own_records_with_designs_fields(run):
    result, out, _ = run
    doc = json.loads((out / "results.json").read_text())
    # DESIGN.md's fields, by their names
    assert {"study", "status", "variables", "targets", "solver", "quantities",
            "hardpoint_files", "suspopt_version", "study_sha256"} <= set(doc)
    assert {"iterations", "time_s", "message"} <= set(doc["solver"])
    (t,) = doc["targets"]
    assert {"name", "kind", "goal", "tolerance", "predicted", "verified", "unit",
            "pass"} <= set(t)
    assert t["name"] == "front.kpi_deg" and t["goal"] == [None, 25.0]
    # read back through the model that wrote it: the run's own records
    back = Results.read(out)
    assert back.targets == list(result.targets.values())
    assert back.variables == result.variables == []
    assert back.targets[0].passed is t["pass"]


def test_a_section_is_one_registration(run):
    """The throw-away section: produced into report_data.json, typed on reading, drawn
    into the report, with no other file touched."""
    result, out, _ = run
    raw = json.loads((out / "report_data.json").read_text())
    z_design = float(result.context.hardpoints["front"].points["wheel_center"][2])
    assert raw["wheel_centre"]["z_mm"]["optimised"] == pytest.approx(z_design)
    data = ReportData.read(out)
    assert isinstance(data.section("wheel_centre"), WheelCentre)
    html = (out / "report.html").read_text()
    assert "Wheel centre" in html and "Wheel-centre height [mm]" in html
    assert f"{z_design:.2f}" in html


def test_every_registered_section_has_a_producer_and_a_builder():
    import suspopt.report.contents  # noqa: F401  (attaches the builders)
    import suspopt.study.report_data  # noqa: F401  (attaches the producers)
    assert {"ride", "roll", "braking", "strut", "adjuster"} <= set(SECTIONS)
    for s in SECTIONS.values():
        assert s.produce is not None and s.build is not None, s.key


#: a quantity name's unit suffix (the naming rule of docs/) -> its unit
SUFFIX = {"_deg_per_kN_m": "deg/kN m", "_deg_per_kN": "deg/kN", "_mm_per_kN": "mm/kN",
          "_deg_per_deg": "deg/deg", "_deg_per_g": "deg/g",
          "_N_m_per_deg": "N m/deg", "_deg_per_mm": "deg/mm", "_N_per_mm": "N/mm",
          "_per_mm": "1/mm", "_mm": "mm", "_deg": "deg", "_pct": "%", "_hz": "Hz"}


def test_units_carried_in_the_document_match_the_names(run):
    _, out, _ = run
    units = ReportData.read(out).units
    results = Results.read(out)
    assert set(results.quantities) <= set(units)
    checked = 0
    for name, unit in units.items():
        suffix = next((s for s in SUFFIX if name.endswith(s)), None)    # longest first
        if suffix is not None:
            assert unit == SUFFIX[suffix], name
            checked += 1
    assert checked >= 15


def test_the_report_labels_quantities_by_the_documents_units():
    """A quantity's unit in a model section's table is the document's (the registry's
    at writing time), not a label the report keeps."""
    from suspopt.documents.report_data import Roll
    from suspopt.report.sections.models import roll

    results = Results.model_validate({
        "study": "s", "status": "optimal", "variables": [], "targets": [], "solver": {},
        "quantities": {"roll_gradient_deg_per_g": 2.5, "lltd_front": 0.55}})
    data = ReportData.of({"baseline_quantities": {"roll_gradient_deg_per_g": 3.0},
                          "units": {"roll_gradient_deg_per_g": "furlong/g",
                                    "lltd_front": "-"}}, "report_data.json")
    part = Roll.model_validate({"ramp": {"baseline": {}, "optimised": {}}})
    table = roll(results, data, part).blocks[1]
    assert table.rows[0] == ["roll_gradient_deg_per_g", "3.000", "2.500", "furlong/g"]
    assert table.rows[1][0] == "lltd_front" and table.rows[1][-1] == "-"


def test_the_run_folder_and_the_sweep_store_are_recorders(run, tmp_path):
    from suspopt.study.sweep.store import Store

    _, _, folder = run
    assert isinstance(folder, Recorder)
    store = Store.create(tmp_path / "sweep.sqlite", {"paths": [], "outputs": []})
    try:
        assert isinstance(store, Recorder)
    finally:
        store.close()


def test_a_tampered_section_is_refused_naming_its_key(run, tmp_path):
    from suspopt.errors import InputError

    _, out, _ = run
    raw = json.loads((out / "report_data.json").read_text())
    raw["wheel_centre"] = {"z_mm": {"baseline": "high"}}
    with pytest.raises(InputError) as err:
        ReportData.of(raw, tmp_path / "report_data.json")
    assert err.value.key == "wheel_centre.z_mm.baseline"
