"""Run-folder reading, figure scripts and the report on tiny synthetic studies with known answers.

The studies come from postproc/synthetic_study.py (write_synthetic_study): <k> is
constant to gamma = 0.5 and then exactly (n_disks / n_clusters) * c_seed *
0.5 / gamma, so beta = 1 for every run and for their mean; -Pxy =
1e-3 rate^0.5 c_seed (noise-free here) so its log-log slope against the rate
is exactly 0.5 and it does not change with gamma.
"""
from dataclasses import replace
import json
import os
import re
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from postproc.synthetic_study import STRESS_RATE_EXPONENT, write_synthetic_study  # noqa: E402

from postproc import estimates, paper, report, text  # noqa: E402
from postproc.base.runfolder import RunFolder  # noqa: E402
from postproc.figures import fig3_mean_fragment_size, fig6_shear_stress  # noqa: E402
from postproc.runs import RunFolderWarning, group_by_rate, load_study, one_scene, open_study  # noqa: E402

RATES = (-3.0, -2.5)
SEEDS = (0, 1)
N_DISKS, N_CLUSTERS = 200, 4
SMALL = dict(log_rates=RATES, seeds=SEEDS, n_disks=N_DISKS, n_clusters=N_CLUSTERS, n_rows=501,
             gamma_max=5.0, snapshot_strains=(0.0, 0.5, 1.0, 5.0), stress_noise=0.0)
# exact curves: only least-squares rounding separates beta from 1
EXACT = 1e-9


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("studies") / "tiny"
    write_synthetic_study(folder, **SMALL)
    return folder


@pytest.fixture(scope="module")
def study(study_dir):
    return open_study(study_dir)


def test_load_study_finds_every_run_with_its_parameters(study_dir):
    runs = load_study(study_dir)
    assert len(runs) == len(RATES) * len(SEEDS)
    groups = group_by_rate(runs)
    assert list(groups) == list(RATES)                    # slowest first
    for log_rate, rs in groups.items():
        assert [r.seed for r in rs] == list(SEEDS)
        assert all(r.rate == pytest.approx(10.0 ** log_rate, rel=1e-12) for r in rs)
    run = runs[0]
    assert run.finished and run.usable and not run.partial
    assert run.preset == "synthetic" and run.n_disks == N_DISKS and run.n_clusters == N_CLUSTERS
    assert len(run.timeseries) == SMALL["n_rows"]
    assert run.snapshot_strains() == [0.0, 0.5, 1.0, 5.0]


def test_snapshot_is_the_nearest_within_tolerance_or_none(study_dir):
    run = load_study(study_dir)[0]
    snap = run.snapshot(0.98)                               # nearest target 1.0
    assert snap["target_gamma"] == 1.0 and snap["positions"].shape == (N_DISKS, 2)
    assert isinstance(snap["L"], float)
    assert run.snapshot(3.0) is None                        # nothing within 0.05
    assert run.snapshot(4.0, tolerance=np.inf)["target_gamma"] == 5.0
    assert set(run.snapshot(0.0, keys=("bonds",))) == {"bonds", "target_gamma"}


def test_malformed_folders_are_skipped_with_a_warning(tmp_path):
    write_synthetic_study(tmp_path, **{**SMALL, "log_rates": (-3.0,), "seeds": (0,)})
    (tmp_path / "no_timeseries").mkdir()
    RunFolder(tmp_path / "no_timeseries").run_json.write_text(json.dumps({"config": {"shear_rate": 1e-3}}))
    (tmp_path / "empty").mkdir()
    (tmp_path / "notes.toml").write_text("files beside the runs are not runs\n")
    with pytest.warns(RunFolderWarning) as caught:
        runs = load_study(tmp_path)
    assert len(runs) == 1
    message = str(caught[0].message)
    assert "no_timeseries" in message and "empty" in message and "notes.toml" not in message


def test_partial_and_failed_runs(tmp_path):
    """A running run with rows is used and marked partial; a failed run is not used."""
    write_synthetic_study(tmp_path, **{**SMALL, "log_rates": (-3.0,), "seeds": (0, 1, 2)})
    folders = sorted(p for p in tmp_path.iterdir() if p.is_dir())
    for folder, status in zip(folders[1:], ("running", "failed: overlap 0.9")):
        info = json.loads(RunFolder(folder).run_json.read_text())
        info["status"] = status
        RunFolder(folder).run_json.write_text(json.dumps(info))
    # a half-written last line, as in a run being written
    with open(RunFolder(folders[1]).timeseries, "a") as handle:
        handle.write("99999,5.01,12")
    s = open_study(tmp_path)
    assert [r.status.split(":")[0] for r in s.runs] == ["finished", "running", "failed"]
    assert [r.name for r in s.used] == [f.name for f in folders[:2]]
    assert s.used[1].partial and s.used[1].timeseries_notes == ["1 incomplete row(s) dropped"]
    assert len(s.used[1].timeseries) == SMALL["n_rows"]
    assert "(1 partial)" in text.runs_per_rate_text(s.by_rate)
    assert [r.name for r in open_study(tmp_path, finished_only=True).used] == [folders[0].name]


def test_block_and_window_averages():
    gamma = np.arange(0, 101) * 0.01                        # 0 .. 1 every 0.01
    values = gamma.copy()
    centres, means = estimates.block_average(gamma, values, 0.1)
    assert len(centres) == 10                              # the last block closes at 1.0
    np.testing.assert_allclose(means, centres, atol=1e-12)  # a linear function: block mean = its centre
    np.testing.assert_allclose(centres[:9], 0.045 + 0.1 * np.arange(9), atol=1e-12)


def test_verdict_rule():
    allowed = (0.0, 2.0)
    assert paper.verdict(1.0, (0.5, 1.5), allowed) == paper.AGREES
    assert paper.verdict(3.0, (2.5, 3.5), allowed) == paper.DISAGREES
    assert paper.verdict(1.9, (1.5, 2.5), allowed) == paper.INCONCLUSIVE
    assert paper.verdict(1.0, (np.nan, np.nan), allowed).startswith(paper.INCONCLUSIVE)
    assert paper.verdict(np.nan, (np.nan, np.nan), allowed) == paper.NOT_MEASURED
    assert paper.verdict(2.0, (1.9, 2.1), (11 / 6, np.inf)) == paper.AGREES


def test_fig3_and_fig6_write_their_files(study_dir, tmp_path):
    for module in (fig3_mean_fragment_size, fig6_shear_stress):
        written = module.main([str(study_dir), "--figures", str(tmp_path)])
        assert sorted(p.name for p in written) == [f"{module.STEM}.pdf", f"{module.STEM}.png"]
        assert all(p.parent == tmp_path and p.stat().st_size > 1000 for p in written)


def test_report_beta_and_verdicts(study_dir, study, tmp_path):
    fig3_mean_fragment_size.main([str(study_dir), "--figures", str(tmp_path)])
    output = tmp_path / "REPORT.md"
    path, claims = report.main([str(study_dir), "--figures", str(tmp_path), "--output", str(output),
                                "--n-boot", "50"])
    text = output.read_text()
    by_key = {}
    for c in claims:
        by_key.setdefault(c.key, []).append(c)
    betas = by_key["beta"]
    assert len(betas) == len(RATES)
    for c in betas:
        assert abs(c.value - 1.0) < EXACT
        assert c.verdict == paper.AGREES                   # [1, 1] inside the paper's [0, 2]
    # <k>(0) = disks per cluster, not the paper's 2/3 of it: outside its +-10 %
    assert by_key["initial_size"][0].verdict == paper.DISAGREES
    assert by_key["initial_size"][0].value == pytest.approx(N_DISKS / N_CLUSTERS * np.mean(
        [1.0 + 0.02 * (s % 5 - 2) for s in SEEDS]), rel=1e-12)
    slope_05 = by_key["stress_rate"][0]
    assert abs(slope_05.value - STRESS_RATE_EXPONENT) < EXACT
    assert slope_05.verdict == paper.AGREES
    for c in by_key["stress_strain"]:
        assert abs(c.value) < EXACT                         # noise-free and constant in gamma
    assert all(not c.verdict.startswith(paper.NOT_MEASURED) for c in by_key["alpha"])
    # <k> stays at <k>(0) up to gamma = 0.5 in the synthetic runs, so the onset's context is exactly 1
    assert all(re.search(r"at gamma = 0\.5 <k>/<k>\(0\) = 1 ± 0(;|$)", c.ours) for c in by_key["onset"]), \
        [c.ours for c in by_key["onset"]]
    assert "| claim | paper (allowed range) | ours | runs | verdict |" in text
    assert all(run.name in text for run in study.runs)
    assert "![Fig. 3: mean fragment size against strain](fig3_mean_fragment_size.png)" in text
    assert "not made yet" in text                           # fig2, 4, 5, 6 were not made here


def test_report_on_a_study_short_of_gamma_5(tmp_path):
    """No run reaches gamma = 5: P(k) and the gamma = 5 stress slope are 'not yet measured'."""
    folder = tmp_path / "short"
    write_synthetic_study(folder, **{**SMALL, "n_rows": 101, "gamma_max": 1.0,
                                     "snapshot_strains": (0.0, 0.5, 1.0)})
    _, claims = report.main([str(folder), "--figures", str(tmp_path), "--output", str(tmp_path / "R.md"),
                             "--n-boot", "20"])
    for c in claims:
        if c.key == "alpha" or (c.key == "stress_rate" and "gamma = 5" in c.claim):
            assert c.verdict.startswith(paper.NOT_MEASURED), c
    strain, note = estimates.distribution_strain(open_study(folder).used)
    assert strain == 1.0 and "largest snapshot strain common" in note


def test_a_study_of_two_scenes_is_reported_one_scene_at_a_time(study, tmp_path):
    """Pooling a small and a large scene per rate would mix two systems (their <k>(0) differ by
    the disks per cluster): the report reads the scene with the most runs, --preset the other,
    and says how many runs it leaves out."""
    folder = tmp_path / "two_scenes"
    write_synthetic_study(folder, **{**SMALL, "seeds": (0, 1, 2), "preset": "small"})
    write_synthetic_study(folder, **{**SMALL, "seeds": (0,), "preset": "large", "n_disks": 2 * N_DISKS})
    assert one_scene(study) == (study, [])                  # one scene: kept whole
    both = open_study(folder)
    narrowed, others = one_scene(both)
    assert {r.preset for r in narrowed.used} == {"small"} and others == ["large"]
    assert [len(rs) for rs in narrowed.by_rate.values()] == [3] * len(RATES)
    output = tmp_path / "R.md"
    _, claims = report.main([str(folder), "--figures", str(tmp_path), "--output", str(output), "--n-boot", "20"])
    initial = next(c for c in claims if c.key == "initial_size")
    assert initial.value == pytest.approx(N_DISKS / N_CLUSTERS * np.mean(
        [1.0 + 0.02 * (s % 5 - 2) for s in (0, 1, 2)]), rel=1e-12)
    assert f"leaves out {len(RATES)} usable runs of `large`" in output.read_text()
    _, claims = report.main([str(folder), "--figures", str(tmp_path), "--output", str(output), "--n-boot", "20",
                             "--preset", "large"])
    initial = next(c for c in claims if c.key == "initial_size")
    assert initial.value == pytest.approx(2 * N_DISKS / N_CLUSTERS * (1.0 - 0.04), rel=1e-12)
    assert f"leaves out {3 * len(RATES)} usable runs of `small`" in output.read_text()
    with pytest.raises(SystemExit, match="no run of the scene preset 'huge'"):
        one_scene(both, "huge")
    unfinished = replace(both, used=narrowed.used, finished_only=True)   # `large` has runs, none usable
    with pytest.raises(SystemExit, match="no usable run of the scene preset 'large' \\(none finished\\)"):
        one_scene(unfinished, "large")


def test_a_compiled_dashpot_run_is_compared_apart_in_the_consistency_rows(tmp_path):
    """The compiled dashpot laws keep no per-pair forces, so a snapshot's disk_stress lacks the dashpots'
    share that the time series has: such a run's stress rows are labelled apart (their gap is that share,
    here a made-up 10 %), and the others still agree to rounding."""
    folder = tmp_path / "dashpots"
    write_synthetic_study(folder, **{**SMALL, "log_rates": (-3.0,)})
    compiled = RunFolder(sorted(folder.iterdir())[0])
    info = json.loads(compiled.run_json.read_text())
    info["physics"] = {"variant": {"bond_dashpots": True, "contact_dashpot": False, "dashpot_engine": "compiled"}}
    compiled.run_json.write_text(json.dumps(info))
    share = 0.1
    for path in compiled.snapshots.iterdir():
        with np.load(path) as npz:
            arrays = dict(npz)
        arrays["disk_stress"] = arrays["disk_stress"] * (1 - share)
        np.savez_compressed(path, **arrays)
    rows, skipped = report.consistency_rows(open_study(folder))
    assert skipped == 0
    by_label = {row[0]: float(row[1]) for row in rows}
    apart = [label for label in by_label if label.endswith(report.WITHOUT_DASHPOTS)]
    assert len(apart) == 3 and all(compiled.path.name in row[2] for row in rows if row[0] in apart)
    # the gap is the share removed, to the 2 digits the table prints
    assert all(by_label[label] == pytest.approx(share, rel=0.05) for label in apart)
    # the stock run's stress rows: rounding only (synthetic disk_stress sums to the row in float64;
    # the synthetic snapshots' fragments are not the time series' <k>, so that row is not checked)
    stock = [label for label in by_label if label.startswith("sum(") and label not in apart]
    assert len(stock) == 3 and all(by_label[label] < 1e-9 for label in stock)
    assert rows[-1][0].startswith("<k>")
