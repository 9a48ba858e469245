"""Build a scene of crushable clusters: yade -n -x yade_scripts/build_scene.py PRESET SEED [n_small N_small n_large N_large]

Writes scenes/<preset>_seed<SEED>.npz (positions, radii, masses, cluster ids,
bonds, cell size, and the parameters and seed that made it) and prints the
scene's report; make scene then draws the initial configuration coloured by
cluster (paper Fig. 2a) beside it (python3 -m postproc.figures.scene). Counts given after the seed override the preset
('-' keeps the preset's value).
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import build_scene  # noqa: E402

if __name__ == "__main__":
    build_scene.main(sys.argv[1:])
