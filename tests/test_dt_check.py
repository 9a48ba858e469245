"""A table line whose dt the time-step studies found inadequate is named by make plan and make
sweep (yade_scripts/lib/sweeps/dt_check.py over results/dt_verdicts.json); the committed verdicts
are what the committed time-step studies give (postproc/studies/dt_verdicts.py)."""
import json

import pytest

from postproc.studies import dt_verdicts
from yade_scripts.lib.cli import sweep
from yade_scripts.lib.sweeps import dt_check

READINGS = {"k_onset": "<k> below 90 %", "k_half": "<k> halved", "bond_onset": "bond onset"}


def verdict(preset, log_rate, dt, inadequate, variant="frictvisco", study="s"):
    return {"study": study, "preset": preset, "log_rate": log_rate, "variant": variant, "dt": dt,
            "reference_dt": 0.05, "to_gamma": 1.0, "runs": 5, "inadequate": inadequate}


@pytest.fixture
def verdicts(tmp_path):
    path = tmp_path / "dt_verdicts.json"
    path.write_text(json.dumps({"readings": READINGS, "verdicts": [
        verdict("lite", -3.0, 0.2, ["k_onset", "k_half"]), verdict("lite", -3.5, 0.2, []),
        verdict("lite", -2.5, 0.1, ["k_half"]), verdict("demo", -2.5, 0.1, ["k_onset"]),
        verdict("paper", -2.5, 0.2, ["bond_onset"]),
        verdict("lite", -2.5, 0.05, [], variant="bond_dashpots_compiled")]}))
    return path


def flagged(tmp_path, verdicts, rows):
    table = tmp_path / "t.table"
    table.write_text("preset  log_rate  seed  gamma_max  dt  variant\n" + "".join(f"{r}\n" for r in rows))
    return [int(f.split(":")[1]) for f in dt_check.flags(table, verdicts)], dt_check.flags(table, verdicts)


def test_a_verdict_of_the_line_own_cell_decides(tmp_path, verdicts):
    lines, text = flagged(tmp_path, verdicts, ["lite -3.0 0 1 0.2 frictvisco", "lite -3.5 0 1 0.2 frictvisco"])
    assert lines == [2], "10^-3 at dt 0.2 is inadequate, 10^-3.5 adequate"
    assert "<k> below 90 %, <k> halved" in text[0] and "lite 10^-3, dt 0.2 against 0.05" in text[0]


def test_a_faster_rate_or_a_larger_dt_inherits_an_inadequate_verdict_and_a_slower_one_does_not(tmp_path, verdicts):
    lines, _ = flagged(tmp_path, verdicts, ["lite -2.0 0 1 0.2 frictvisco",     # faster and larger than (-2.5, 0.1)
                                            "lite -3.0 0 1 0.4 frictvisco",     # larger dt at -3
                                            "lite -4.0 0 1 0.2 frictvisco",     # slower than every inadequate one
                                            "lite -3.2 0 1 0.1 frictvisco"])    # slower than -3 and a smaller dt
    assert lines == [2, 3]


def test_the_nearest_preset_with_a_verdict_for_the_line_is_used(tmp_path, verdicts):
    """paper at 10^-3, dt 0.2: the paper scene has no verdict there, lite (the next nearest) has."""
    _, text = flagged(tmp_path, verdicts, ["paper -3.0 0 1 0.2 frictvisco", "paper -2.5 0 1 0.2 frictvisco"])
    assert "lite 10^-3" in text[0] and "paper 10^-2.5" in text[1] and "bond onset" in text[1]


def test_a_time_step_comparison_and_another_variant_are_not_flagged(tmp_path, verdicts):
    lines, _ = flagged(tmp_path, verdicts, ["lite -3.0 0 1 0.2 frictvisco", "lite -3.0 0 1 0.05 frictvisco",
                                            "lite -2.5 0 1 0.05 bond_dashpots", "demo -3.0 0 1 0.1 bond_dashpots"])
    assert lines == []


def test_plan_and_the_sweep_name_the_line_before_anything_runs(tmp_path, verdicts, monkeypatch, capsys):
    monkeypatch.setattr(dt_check, "VERDICTS", verdicts)
    table = tmp_path / "t.table"
    table.write_text("preset  log_rate  seed  gamma_max  dt\ndemo -2.5 0 0.01 0.1\n")
    assert sweep.main(["plan", str(table), "1e6"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("sweep: ") and ":2: dt 0.1 at demo 10^-2.5" in err[0], err


def test_without_a_verdicts_file_nothing_is_flagged(tmp_path):
    table = tmp_path / "t.table"
    table.write_text("preset  log_rate  seed  gamma_max  dt\nlite -3.0 0 1 0.2\n")
    assert dt_check.flags(table, tmp_path / "absent.json") == []


@pytest.mark.slow
def test_the_committed_verdicts_are_what_the_committed_time_step_studies_give():
    assert dt_verdicts.TARGET.read_text() == dt_verdicts.text(dt_verdicts.build()), "make dt-verdicts"


def test_a_line_is_flagged_only_for_the_readings_its_study_makes(tmp_path, verdicts):
    """The pressure study reads -Pxy and ln<k> (postproc/base/verdicts.py): a dt inadequate for the
    <k> onsets only is no flag on its table; the cluster-fraction study reads the <k> onset, so it is there."""
    rows = "preset  log_rate  seed  gamma_max  dt  variant\nlite -3.0 0 1 0.2 frictvisco\n"
    for stem, expected in (("pressure_crushable", []), ("cluster_fraction", ["<k> below 90 %"]),
                           ("some_rates", ["<k> below 90 %, <k> halved"])):
        table = tmp_path / f"{stem}.table"
        table.write_text(rows)
        text = dt_check.flags(table, verdicts)
        assert [t.split(" is inadequate for ")[1].split(" (")[0] for t in text] == expected, (stem, text)


def test_a_dt_with_one_run_on_either_side_gets_no_verdict(monkeypatch, tmp_path):
    """One reference run has no seed-to-seed uncertainty: its NaN would read every reading inadequate."""
    def row(dt, runs):
        return {"dt": dt, "runs": runs, "horizon": 0.5, **{k: {"error": 0.0, "uncertainty": 0.1}
                                                           for k in dt_verdicts.TIME_STEP_OBSERVABLES}}
    cells = {"one reference run": [row(0.1, 1), row(0.2, 3)], "one run at the dt": [row(0.05, 3), row(0.1, 1), row(0.2, 3)]}
    monkeypatch.setattr(dt_verdicts, "open_study", lambda path, finished_only: None)
    monkeypatch.setattr(dt_verdicts, "variant_of", lambda study, comparison: "frictvisco")
    monkeypatch.setattr(dt_verdicts.accuracy_dt, "measure", lambda study: {
        name: {"preset": "paper", "log_rate": -4.0, "reference_dt": rows[0]["dt"], "rows": rows}
        for name, rows in cells.items()})
    judged = [(v["reference_dt"], v["dt"]) for v in dt_verdicts.verdicts_of(tmp_path / "accuracy_dt_x")]
    assert judged == [(0.05, 0.2)], judged
