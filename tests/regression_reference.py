"""The stored regression run: a tiny bonded scene sheared by the real engine, its timeseries
kept in tests/reference/ and compared in make test (tests/test_regression.py).

    python3 tests/regression_reference.py --write    (make reference)

rewrites the reference after a deliberate change of the physics; say why in the commit.
The run: four hand-built lattice clusters (hand_built_scenes.lattice_cluster_scene), the
default material and variant, the affine start (bonds break from the first rows),
gamma_dot* = 0.03 to gamma = 0.3 (200 steps at dt 0.05, a row every ~0.01), one thread.
"""
import argparse
import json
import sys
import tempfile
from pathlib import Path

from materials import params
from postproc import runs
from postproc.base.runfolder import RunFolder

REFERENCE = Path(__file__).resolve().parent / "reference"
TIMESERIES = REFERENCE / "lattice_shear_timeseries.csv"
# dt stated: the stored reference was made at 0.05, and it tests the engine, not the default dt
# exact_resume with sync_steps 40: the stored reference was made with a reload every 40 steps
RUN_KEYS = {"shear_rate": 0.03, "gamma_max": 0.3, "dt": 0.05, "start": "affine", "snapshot_strains": [0.0, 0.3],
            "exact_resume": True, "sync_steps": 40}
LATTICE = {"clusters_per_side": 2, "cluster_radius": 6.0, "spacing": 14.0}


def make_run(folder):
    """Shear the reference scene into folder/run; returns the run folder (read back by postproc)."""
    from yade_scripts.lib.run import run_config
    from yade_scripts.lib.scene import hand_built_scenes
    from yade_scripts.lib.run.shear_run import ShearRun
    folder = Path(folder)
    scene = folder / "lattice.npz"
    hand_built_scenes.lattice_cluster_scene(scene, params.load_material(), **LATTICE)
    keys = dict(RUN_KEYS, scene=str(scene), output=str(folder / "run"))
    run_file = folder / "run.toml"
    run_file.write_text("".join(f"{key} = {json.dumps(value)}\n" for key, value in keys.items()))
    ShearRun(run_config.load_run_config(run_file)).execute()
    return RunFolder(folder / "run")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="rewrite tests/reference/ from a fresh run")
    args = parser.parse_args(argv)
    if not args.write:
        parser.print_help()
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        folder = make_run(tmp)
        run = runs.read_run(folder.path)
        REFERENCE.mkdir(exist_ok=True)
        TIMESERIES.write_text(folder.timeseries.read_text())
        print(f"wrote {TIMESERIES} ({len(run.timeseries)} rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
