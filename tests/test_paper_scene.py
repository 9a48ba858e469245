"""The paper-scene comparison (postproc/studies/paper_scene.py and its chart) on synthetic studies.

Four synthetic studies as make study-paper writes them: the paper scene (16 clusters of 50
disks: <k>_0 = 50) and a smaller one (2 clusters of 100: <k>_0 = 100), each with today's
model and with a bond-dashpot model whose <k> is today's times K_FACTOR. Known exactly: the
dashpot model's effect on <k>(0) is (K_FACTOR - 1) <k>(0) and none on <k>/<k>(0) or the
stress; the small scene's ln <k> is off the paper scene's by ln 2 in both models, its
ln(<k>/<k>_0) and -Pxy not at all.
"""
import json
import math
import os
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import pytest  # noqa: E402

from postproc.synthetic_study import write_synthetic_study  # noqa: E402
from test_readings import K_FACTOR, relabel  # noqa: E402

from postproc.figures import paper_scene as scene_figure  # noqa: E402
from postproc.studies import accuracy_scene, readings  # noqa: E402
from postproc.studies import paper_scene  # noqa: E402

DASHPOTS = "bond_dashpots_compiled"
# means over runs of logs of exact curves: rounding only
EXACT = 1e-12


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    root = tmp_path_factory.mktemp("paper_scene")
    shared = dict(log_rates=(-2.5,), seeds=(0, 1, 2), n_rows=201, gamma_max=2.0,
                  snapshot_strains=(0.0, 0.5, 1.0, 2.0), stress_noise=0.0)
    studies = {"paper_study": ("paper", 800, 16, None), "paper_study_dashpots": ("paper", 800, 16, DASHPOTS),
               "paper_rungs": ("small", 200, 2, None), "paper_rungs_dashpots": ("small", 200, 2, DASHPOTS)}
    for name, (preset, disks, clusters, variant) in studies.items():
        for folder in write_synthetic_study(root / name, preset=preset, n_disks=disks, n_clusters=clusters, **shared):
            relabel(folder, "variant", variant or readings.BASELINE_VARIANT, K_FACTOR if variant else 1.0)
            relabel(folder, "scene", f"scenes/{preset}_seed{{seed:02d}}.npz", 1.0)
    figures, report = root / "figures", root / "reports" / "paper_scene.md"
    paper_scene.main([str(root / name) for name in studies] + ["--figures", str(figures), "--output", str(report)])
    scene_figure.main(["--figures", str(figures)])
    return json.loads(paper_scene.result_file(figures).read_text()), report.read_text(), figures


@pytest.mark.slow
def test_the_dashpot_model_is_an_arm_with_its_known_effect(outputs):
    data, _, _ = outputs
    effects = data["models"]["effects"]
    assert set(effects) == {"paper", "small"}
    for scene, rates in effects.items():
        base_k0 = data["models"]["cells"][scene]["-2.5"][readings.BASELINE]["k0"][0]
        cell = rates["-2.5"][DASHPOTS]
        assert cell["k0"][0] == pytest.approx((K_FACTOR - 1) * base_k0, rel=EXACT)
        for name in ("k_ratio_0.5", "broken_1", "onset", "pxy_0.5"):
            assert cell[name][0] == pytest.approx(0.0, abs=EXACT), (scene, name)


@pytest.mark.slow
def test_the_small_scene_is_compared_with_the_paper_scene_in_each_model(outputs):
    data, _, _ = outputs
    assert set(data["scales"]) == {readings.BASELINE, DASHPOTS}
    for model, result in data["scales"].items():
        comparison = result["-2.5"]
        assert comparison["reference_preset"] == paper_scene.REFERENCE_PRESET
        small = next(r for r in comparison["rows"] if r["preset"] == "small")
        assert small["ln_k"]["error"] == pytest.approx(math.log(2.0), abs=EXACT), model
        assert small[accuracy_scene.NORMALISED]["error"] < EXACT and small["shear_stress"]["error"] < EXACT


@pytest.mark.slow
def test_claims_per_model_and_scene_and_the_report(outputs):
    data, text, figures = outputs
    assert {m: set(p) for m, p in data["claims"].items()} == {readings.BASELINE: {"paper", "small"},
                                                              DASHPOTS: {"paper", "small"}}
    k0 = {m: next(c for c in data["claims"][m]["paper"] if c["key"] == "initial_size")["value"]
          for m in data["claims"]}
    assert k0[DASHPOTS] == pytest.approx(K_FACTOR * k0[readings.BASELINE], rel=EXACT)
    for section in ("## Runs", "## The claims at the paper's scale, both models", "## What each scene gets right",
                    "## The two models side by side", "## The scale rungs: speed against accuracy"):
        assert section in text
    assert f"| claim | paper (allowed range) | {readings.BASELINE} | {DASHPOTS} |" in text
    assert f"| claim | {readings.BASELINE}: small | {readings.BASELINE}: paper | {DASHPOTS}: small |" in text
    assert (figures / f"{paper_scene.NAME}.png").is_file()
    assert f"../figures/{paper_scene.NAME}.png" in text          # the report beside reports/ links its chart


def test_a_missing_study_folder_is_named(tmp_path):
    with pytest.raises(SystemExit, match="no study folder .*absent"):
        paper_scene.main([str(tmp_path / "absent")])


def test_a_rate_one_model_did_not_run_gets_its_cost_at_that_models_speed(tmp_path):
    # today's model at 10^-2.5 and 10^-3, the dashpot model at 10^-2.5 only; synthetic wall times
    # are 60 (1 + seed) s, so the dashpot runs take 120 s on average for 2 / 10^-2.5 t0: a run to
    # gamma 2 at 10^-3 takes 120 * 10^0.5 s at that speed
    shared = dict(seeds=(0, 1, 2), n_rows=41, gamma_max=2.0, snapshot_strains=(0.0, 2.0), stress_noise=0.0,
                  preset="paper", n_disks=800, n_clusters=16)
    for name, variant, rates in (("paper_study", None, (-3.0, -2.5)), ("paper_study_dashpots", DASHPOTS, (-2.5,))):
        for folder in write_synthetic_study(tmp_path / name, log_rates=rates, **shared):
            relabel(folder, "variant", variant or readings.BASELINE_VARIANT, 1.0)
            relabel(folder, "scene", "scenes/paper_seed{seed:02d}.npz", 1.0)
    study = paper_scene.merged([tmp_path / "paper_study", tmp_path / "paper_study_dashpots"])
    costs = paper_scene.missing_costs(study)
    assert set(costs) == {DASHPOTS} and set(costs[DASHPOTS]) == {"-3.0"}
    cost = costs[DASHPOTS]["-3.0"]
    assert cost["gamma"] == 2.0 and cost["from_rates"] == [-2.5]
    assert cost["core_hours_per_run"] == pytest.approx(120.0 * 10 ** 0.5 / 3600, rel=EXACT)
    assert paper_scene.not_run_cell(cost).startswith(f"not run: ~{cost['core_hours_per_run']:.3g} core-hours")


def test_a_missing_rate_is_costed_at_the_speed_of_the_nearest_rate_run(tmp_path):
    # the dashpot model at 10^-2.5 and 10^-3, today's at 10^-3.5 too: the same 120 s per run on average
    # at both rates is 120 / (2 / 10^-3) s per t0 at 10^-3, the nearest to 10^-3.5 (pooling both rates
    # would give a dearer t0), so a run to gamma 2 at 10^-3.5 costs 120 * 10^0.5 s
    shared = dict(seeds=(0, 1, 2), n_rows=41, gamma_max=2.0, snapshot_strains=(0.0, 2.0), stress_noise=0.0,
                  preset="paper", n_disks=800, n_clusters=16)
    for name, variant, rates in (("paper_study", None, (-3.5, -3.0, -2.5)),
                                 ("paper_study_dashpots", DASHPOTS, (-3.0, -2.5))):
        for folder in write_synthetic_study(tmp_path / name, log_rates=rates, **shared):
            relabel(folder, "variant", variant or readings.BASELINE_VARIANT, 1.0)
            relabel(folder, "scene", "scenes/paper_seed{seed:02d}.npz", 1.0)
    study = paper_scene.merged([tmp_path / "paper_study", tmp_path / "paper_study_dashpots"])
    cost = paper_scene.missing_costs(study)[DASHPOTS]["-3.5"]
    assert cost["from_rates"] == [-3.0]
    assert cost["core_hours_per_run"] == pytest.approx(120.0 * 10 ** 0.5 / 3600, rel=EXACT)


def test_a_claim_beyond_the_runs_strain_is_costed_and_an_unrun_cell_shows_the_smaller_scene(tmp_path):
    # runs to gamma 2 and 60 (1 + seed) s each (120 s on average): alpha at gamma 5 is out of reach, and
    # extending a run by 3 in gamma costs 120 * 3 / 2 s at its own speed; the dashpot model did not run
    # the paper scene at 10^-3, the small scene did, so that cell quotes the small scene's verdict
    shared = dict(seeds=(0, 1, 2), n_rows=41, gamma_max=2.0, snapshot_strains=(0.0, 2.0), stress_noise=0.0)
    lines = (("paper_study", None, (-3.0, -2.5), ("paper", 800, 16)),
             ("paper_study_dashpots", DASHPOTS, (-2.5,), ("paper", 800, 16)),
             ("paper_rungs_dashpots", DASHPOTS, (-3.0, -2.5), ("small", 200, 2)))
    for name, variant, rates, (preset, disks, clusters) in lines:
        for folder in write_synthetic_study(tmp_path / name, log_rates=rates, preset=preset, n_disks=disks,
                                            n_clusters=clusters, **shared):
            relabel(folder, "variant", variant or readings.BASELINE_VARIANT, 1.0)
            relabel(folder, "scene", f"scenes/{preset}_seed{{seed:02d}}.npz", 1.0)
    study = paper_scene.merged([tmp_path / name for name, *_ in lines])
    data = json.loads(json.dumps(paper_scene.measure(study, [], n_boot=200)))
    table = "\n".join(paper_scene.claims_section(data))
    alpha = next(row for row in table.splitlines() if row.startswith("| P(k) ~ k^-alpha") and "(10^-2.5)" in row)
    today = alpha.split(" | ")[2]
    assert today == f"not measured: 10^-2.5 runs end at gamma 2, ~{120.0 * 3 / 2 / 3600:.3g} more core-hours per run " \
                    "to gamma 5"
    small = {c["claim"]: c for c in data["claims"][DASHPOTS]["small"]}
    onset = next(row for row in table.splitlines() if row.startswith("| <k> starts to fall") and "(10^-3)" in row)
    name = onset.split(" | ")[0].lstrip("| ")
    dashpots = onset.split(" | ")[3].rstrip(" |")
    assert dashpots.startswith("not run: ~")
    assert dashpots.endswith(f"; small scene: {paper_scene.value_cell(small[name])}")
