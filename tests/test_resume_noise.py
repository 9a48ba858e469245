"""A default run (a checkpoint is a save, the scene kept) killed and resumed on a real packed scene
agrees with its uninterrupted self within the seed-to-seed spread of every reading made of it.

Demo scene, gamma_dot* = 10^-2.5 to gamma 2 (the rate where bonds break fastest), seeds 0-3
uninterrupted; seed 0 killed with SIGKILL after a checkpoint near gamma 0.6 and resumed. The resumed
rows follow another force-summation order from the checkpoint on, a perturbation that grows in
the sheared flow; measured here, at gamma 2 the resumed readings equal the uninterrupted ones but
for -Pxy (1e-7 of the seeds' standard deviation). The test allows one standard deviation of four seeds: a resume that lost or repeated
strain, or restarted the scene, would move the readings by a seed's spread or more (or fail the
row check), while the growing round-off stays far below it.
"""
import json

import numpy as np
import pandas as pd
import pytest

from yade_scripts.lib.scene import scene_builder

from shear_processes import kill_after_a_checkpoint, yade_run

pytestmark = [pytest.mark.yade]

RATE = 10 ** -2.5
GAMMA = 2.0
SEEDS = (0, 1, 2, 3)
ALLOWED_SEED_SDS = 1.0


def write_run(folder, name, seed, **keys):
    keys = dict({"scene": str(scene_builder.ensure_scene("demo", seed)), "output": str(folder / name), "seed": seed,
                 "shear_rate": RATE, "gamma_max": GAMMA, "snapshot_strains": [0.0]}, **keys)
    path = folder / f"{name}.toml"
    path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in keys.items()))
    return path


def finish(path):
    process = yade_run(path)
    _, err = process.communicate(timeout=600)
    assert process.returncode == 0, err[-2000:]
    return err


def readings(folder):
    """What the reports read of a run: ln<k> and the bonds left at its end, the mean -Pxy after the
    onset, the onset (5 % of the bonds broken) and the largest fragment at the end."""
    rows = pd.read_csv(folder / "timeseries.csv")
    first = rows.intact_bonds.iloc[0]
    onset = rows.gamma[(first - rows.intact_bonds) / first >= 0.05].iloc[0]
    return {"ln<k>": float(np.log(rows.mean_fragment_size.iloc[-1])),
            "bonds left": float(rows.intact_bonds.iloc[-1] / first),
            "-Pxy": float(-rows.Pxy[rows.gamma >= 0.5].mean()), "onset": float(onset),
            "largest": float(rows.largest_fragment.iloc[-1])}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("resume_noise")
    for seed in SEEDS:
        finish(write_run(folder, f"seed{seed}", seed, checkpoint_interval_s=1e9))
    path = write_run(folder, "killed", 0, checkpoint_interval_s=0.5)
    rows_at_kill = kill_after_a_checkpoint(yade_run(path), folder / "killed", rows=60)
    err = finish(path)
    return folder, rows_at_kill, err


def test_a_resumed_default_run_agrees_with_its_uninterrupted_self_within_the_seed_spread(runs):
    folder, rows_at_kill, err = runs
    assert "resuming at gamma" in err and rows_at_kill < 1 + round(GAMMA / 0.01), "killed before the end"
    resumed, whole = pd.read_csv(folder / "killed" / "timeseries.csv"), pd.read_csv(folder / "seed0" / "timeseries.csv")
    assert np.array_equal(resumed.step.to_numpy(), whole.step.to_numpy()), "a row lost or repeated"
    by_seed = {seed: readings(folder / f"seed{seed}") for seed in SEEDS}
    mine = readings(folder / "killed")
    for key, value in mine.items():
        spread = float(np.std([by_seed[seed][key] for seed in SEEDS], ddof=1))
        difference = abs(value - by_seed[0][key])
        assert difference <= ALLOWED_SEED_SDS * spread, (key, value, by_seed[0][key], spread)
