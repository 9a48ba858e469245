"""The readings study (postproc/studies/readings.py) on synthetic runs with known answers.

Synthetic runs (postproc/synthetic_study.py): <k> = <k>(0) seed_factor(seed) up to gamma 0.5,
then <k>(0) 0.5 / gamma, intact bonds in proportion; -Pxy = 1e-3 rate^0.5 seed_factor(seed)
(1 + noise). An arm here is a copy of the baseline's runs relabelled (variant, start or
preset) with its <k> and intact bonds multiplied by a known factor, so its effect on
<k>(0) is known exactly and its effect on <k>/<k>(0) and the onset is zero.
"""
import json
import os
import shutil
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import pytest  # noqa: E402

from postproc.synthetic_study import write_synthetic_study  # noqa: E402

from postproc import pairing, report  # noqa: E402
from postproc.base.runfolder import RunFolder  # noqa: E402
from postproc.runs import open_study  # noqa: E402
from postproc.studies import readings  # noqa: E402

K_FACTOR = 2.0
ARMS = {"bond_dashpots": ("variant", "bond_dashpots"), "affine start": ("start", "affine"),
        "isolated disks kept": ("scene", "scenes/synthetic_isolated_seed{seed:02d}.npz")}


def relabel(folder, key, value, factor):
    files = RunFolder(folder)
    info = json.loads(files.run_json.read_text())
    info["config"][key] = value.format(seed=info["config"]["seed"])
    files.run_json.write_text(json.dumps(info))
    if factor == 1.0:
        return
    rows = pd.read_csv(files.timeseries)
    rows["mean_fragment_size"] *= factor
    rows.to_csv(files.timeseries, index=False)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = tmp_path_factory.mktemp("readings")
    folders = write_synthetic_study(root / "readings", seeds=range(4), n_disks=2000, n_clusters=4, n_rows=201,
                                    gamma_max=1.0, snapshot_strains=(0.0, 1.0))
    for folder in folders:  # the baseline: the study's own variant and start
        relabel(folder, "variant", readings.BASELINE_VARIANT, 1.0)
        relabel(folder, "start", readings.BASELINE_START, 1.0)
    for arm, (key, value) in ARMS.items():
        for folder in folders:
            copy = folder.with_name(folder.name + "_" + arm.replace(" ", "_"))
            shutil.copytree(folder, copy)
            relabel(copy, key, value, K_FACTOR)
    return open_study(root / "readings")


def test_each_run_gets_its_arm_and_scene(study):
    arms = {readings.arm_of(r) for r in study.used}
    assert arms == {readings.BASELINE, *ARMS}
    assert {readings.scene_of(r) for r in study.used} == {"synthetic"}


def test_effects_are_the_known_ones(study):
    data = readings.measure(study)
    for log_rate, cell in data["effects"]["synthetic"].items():
        base_k0 = data["cells"]["synthetic"][log_rate][readings.BASELINE]["k0"][0]
        for arm in ARMS:
            diff, low, high = cell[arm]["k0"]
            assert diff == pytest.approx((K_FACTOR - 1) * base_k0, rel=1e-12)
            assert low > 0, "a doubled <k>(0) over 4 seeds must be significant"
            # a scaled <k> leaves <k>/<k>(0), the broken bonds, the onset and the stress unchanged
            for name in ("k_ratio_0.5", "k_ratio_1", "broken_0.5", "onset", "pxy_0.5"):
                assert cell[arm][name][0] == pytest.approx(0.0, abs=1e-12), (arm, name)
    base_slope = data["pxy_rate_slopes"]["synthetic"][readings.BASELINE][0]
    assert base_slope == pytest.approx(0.5, abs=0.05)  # -Pxy ~ rate^0.5 by construction


def test_paired_intervals_are_the_known_ones(study):
    """Every arm but the isolated disks starts from the baseline's scenes, so it pairs by seed. The doubled
    <k>(0) differs from the baseline's by k0 per seed: its paired half-width is exactly t(n-1) SD(k0)/sqrt(n),
    narrower than Welch's, which also counts the spread of the doubled values; the unchanged quantities
    differ by 0 in every pair."""
    from scipy import stats
    data = readings.measure(study)
    for log_rate, cell in data["paired_effects"]["synthetic"].items():
        base = [readings.quantities()["k0"][1](r) for r in study.used
                if readings.arm_of(r) == readings.BASELINE and r.log_rate == float(log_rate)]
        n = len(base)
        half = stats.t.ppf(0.975, n - 1) * (K_FACTOR - 1) * np.std(base, ddof=1) / np.sqrt(n)
        for arm in ("bond_dashpots", "affine start"):
            diff, low, high, pairs = cell[arm]["k0"]
            assert pairs == n == 4
            assert diff == pytest.approx((K_FACTOR - 1) * np.mean(base), rel=1e-12)
            assert (high - low) / 2 == pytest.approx(half, rel=1e-9)
            welch = data["effects"]["synthetic"][log_rate][arm]["k0"]
            assert high - low < welch[2] - welch[1]
            assert cell[arm]["k_ratio_0.5"][:3] == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)
        assert not np.isfinite(cell["isolated disks kept"]["k0"][0]), "other scenes: no pairs"


def test_a_paired_interval_needs_every_run_paired():
    assert np.isnan(pairing.paired({"a": 1.0, "b": 2.0}, {"a": 0.0})[0]), "b has no reference run"
    assert pairing.paired({"a": 1.0, "b": 3.0}, {"a": 0.0, "b": 1.0, "c": 9.0})[:2] == [1.5, pytest.approx(
        1.5 - 12.706204736 * 0.5, rel=1e-9)], "two pairs: t(1) = 12.706"


def test_the_verdict_uses_the_paired_interval_when_there_is_one():
    assert readings.effect_cell([1.0, -0.5, 2.5]) == "1 [-0.5, 2.5]"
    assert readings.effect_cell([1.0, -0.5, 2.5], [1.0, 0.5, 1.5, 5]).endswith("p[0.5, 1.5] *")
    assert not readings.effect_cell([1.0, 0.5, 1.5], [1.0, -0.5, 2.5, 5]).endswith("*")


def test_the_report_of_the_study_has_the_section(study, tmp_path):
    figures = tmp_path / "figures"
    readings.main([str(study.path), "--figures", str(figures)])
    output = tmp_path / "readings.md"
    report.main([str(study.path), "--figures", str(figures), "--output", str(output)])
    text = output.read_text()
    assert "## What explains each disagreement" in text
    assert "### <k>(0), the initial mean fragment size" in text and " *" in text
    assert np.isfinite(json.loads(readings.result_file(figures).read_text())["cells"]["synthetic"]["-3.5"][
        readings.BASELINE]["onset"][0])


def test_a_run_that_went_further_is_censored_at_its_cells_common_strain(tmp_path):
    """A baseline run shared with a longer study reaches gamma 1, its arm's twin stops at 0.5.
    The synthetic onset (5 % broken: 1 - 0.5/gamma = 0.05) is at gamma 0.526, past 0.5: both
    runs must read as censored at 0.5 (the strain the whole cell reached), not 0.526 against
    0.5, which would make a run's length look like an effect of the arm."""
    for base in write_synthetic_study(tmp_path / "cut", log_rates=(-3.0,), seeds=range(2), n_disks=2000,
                                      n_clusters=4, n_rows=201, gamma_max=1.0, snapshot_strains=(0.0,)):
        relabel(base, "variant", readings.BASELINE_VARIANT, 1.0)
        relabel(base, "start", readings.BASELINE_START, 1.0)
        arm = base.with_name(base.name + "_affine")
        shutil.copytree(base, arm)
        relabel(arm, "start", "affine", 1.0)
        rows = pd.read_csv(RunFolder(arm).timeseries)
        rows[rows["gamma"] <= 0.5 + 1e-9].to_csv(RunFolder(arm).timeseries, index=False)
    study = open_study(tmp_path / "cut")
    assert readings.onset(next(r for r in study.used if readings.arm_of(r) == readings.BASELINE)) > 0.52
    data = readings.measure(study)
    cell = data["cells"]["synthetic"]["-3.0"]
    assert cell[readings.BASELINE]["onset"][0] == pytest.approx(0.5, abs=1e-9)
    assert cell["affine start"]["onset"][0] == pytest.approx(0.5, abs=1e-9)
    assert data["effects"]["synthetic"]["-3.0"]["affine start"]["onset"][0] == pytest.approx(0.0, abs=1e-12)


def test_a_baseline_at_another_dt_is_read_at_the_arms_dt_where_other_runs_reach_the_quantity(tmp_path):
    """The arm ran at dt 0.05 to gamma 1, the cell's baseline at 0.2 to gamma 1 (its <k> x 1.5: a time-step
    error), and a time-step study has the baseline at 0.05 to gamma 0.5 (alternates). <k>(0) reads the
    alternates (effect (2 - 1) k0, like for like, not (2 - 1.5) k0); -Pxy at gamma 1, which they do not
    reach, reads the cell's own dt 0.2 runs, and the report names the dt of each."""
    def cell(name, dt, gamma_max, factor, key=None, value=None):
        folders = write_synthetic_study(tmp_path / name, log_rates=(-3.0,), seeds=range(3), n_disks=2000,
                                        n_clusters=4, n_rows=201, gamma_max=gamma_max, snapshot_strains=(0.0,),
                                        dt=dt)
        for folder in folders:
            relabel(folder, "variant", readings.BASELINE_VARIANT, factor)
            relabel(folder, "start", readings.BASELINE_START, 1.0)
            if key:
                relabel(folder, key, value, 1.0)
        return folders
    cell("study", 0.2, 1.0, 1.5)
    for folder in cell("arm", 0.05, 1.0, 2.0, "variant", "bond_dashpots"):
        shutil.move(folder, tmp_path / "study" / (folder.name + "_arm"))
    cell("steps", 0.05, 0.5, 1.0)
    study, steps = open_study(tmp_path / "study"), open_study(tmp_path / "steps")
    k0 = np.array([readings.quantities()["k0"][1](r) for r in steps.used])
    data = readings.measure(study, steps.used)
    chosen = data["baseline_dt"]["synthetic"]["-3.0"]
    assert chosen["arms"] == 0.05 and chosen["quantities"]["k0"] == 0.05 and chosen["quantities"]["pxy_1"] == 0.2
    assert data["effects"]["synthetic"]["-3.0"]["bond_dashpots"]["k0"][0] == pytest.approx(k0.mean(), rel=1e-12)
    assert data["paired_effects"]["synthetic"]["-3.0"]["bond_dashpots"]["k0"][0] == pytest.approx(k0.mean(), rel=1e-12)
    own = readings.measure(study)
    assert own["effects"]["synthetic"]["-3.0"]["bond_dashpots"]["k0"][0] == pytest.approx(0.5 * k0.mean(), rel=1e-12)
    text = "\n".join(readings.effect_tables(data))
    assert f"(n 3, dt 0.05)" in text and "(n 3, dt 0.2 (the arm's 0.05))" in text
    for folder in (tmp_path / "study").glob("*_arm"):  # the arm beside a baseline at its own dt: no note
        shutil.copytree(folder, tmp_path / "steps" / folder.name)
    same = readings.measure(open_study(tmp_path / "steps"))
    assert same["baseline_dt"] == {} and "dt" not in "\n".join(readings.effect_tables(same))
