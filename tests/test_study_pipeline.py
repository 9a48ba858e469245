"""The study pipeline (postproc/study.py over postproc/studies/registry.py): every study's kind
follows from its name, every step names a module that exists, and the steps are the ones the
Makefile's recipes used to spell out. YADE-free."""
import importlib.util
import tomllib

import pytest

from postproc import report, study
from postproc.base import paths
from postproc.studies import registry


def committed_studies():
    return sorted(p.stem for p in (paths.MATERIALS / "sweeps").glob("*.table"))


@pytest.mark.parametrize("name", committed_studies())
def test_every_committed_table_has_a_kind_whose_modules_exist(name):
    kind = registry.KINDS[registry.kind_of(name)]
    for module in filter(None, (kind.measure, *kind.figures)):
        assert importlib.util.find_spec(module) is not None, f"{name}: {module} does not exist"
    if kind.report:
        assert registry.kind_of(name) in report.KINDS, f"{name}: postproc.report cannot write its kind"


def test_the_kind_comes_from_the_name_alone():
    assert [registry.kind_of(n) for n in ("demo", "paper_study_dashpots", "accuracy_dt_lite", "runs/onset_start/",
                                          "results/readings_compiled", "accuracy_scene", "impact")] \
        == ["rates", "rates", "accuracy_dt", "onset", "readings", "accuracy_scene", "impact"]


def test_an_accuracy_dt_study_is_measured_drawn_with_the_default_dt_and_reported():
    steps = study.steps("accuracy_dt_slow")
    assert [s for s, _ in steps] == ["measure", "figures", "report"]
    with open(paths.RUN_DEFAULTS, "rb") as f:
        dt = tomllib.load(f)["dt"]
    assert steps[0][1][1:] == ["-m", "postproc.studies.accuracy_dt", "runs/accuracy_dt_slow"]
    assert steps[1][1][1:] == ["-m", "postproc.figures.speed_accuracy_dt", "runs/accuracy_dt_slow", "--default-dt", str(dt)]
    assert steps[2][1][1:] == ["-m", "postproc.report", "runs/accuracy_dt_slow", "--kind", "accuracy_dt"]


def test_a_redraw_reads_the_archive_and_a_study_of_rates_has_no_measure_step():
    assert [c[1:] for _, c in study.steps("paper_study", archive=True)] == [
        ["-m", "postproc.figures.all", "results/paper_study"],
        ["-m", "postproc.report", "results/paper_study", "--kind", "rates"]]
    assert [s for s, _ in study.steps("demo", only=("report",))] == ["report"]


def test_studies_that_write_their_own_report_read_their_own_archive():
    assert [c[1:] for _, c in study.steps("impact")] == [["-m", "postproc.studies.impact"]]
    assert [c[1:] for _, c in study.steps("paper_scene")] == [["-m", "postproc.studies.paper_scene"],
                                                              ["-m", "postproc.figures.paper_scene"]]


def test_a_missing_study_folder_is_one_line_and_exit_2(capsys):
    assert study.main(["no_such_study_here"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "runs/no_such_study_here is not a study folder" in err[0]


def test_the_pressure_study_reads_its_anchors_folder_and_draws_from_its_json():
    """`make redraw STUDY=pressure` measures results/pressure_anchor (the folder the study reads, not one of
    its own name) and the optional ones that exist (the anchor's arms, the crushable cells, the
    constant-volume runs), and draws from the json alone; its table's name gives the same pipeline."""
    optional = [f"results/{name}" for name in ("pressure_anchor_arms", "pressure_crushable", "ensemble")
                if (paths.RESULTS / name).is_dir()]
    assert [c[1:] for _, c in study.steps("pressure", archive=True)] == [
        ["-m", "postproc.studies.pressure", "results/pressure_anchor", *optional], ["-m", "postproc.figures.pressure"]]
    assert study.steps("pressure_anchor") == study.steps("pressure")
