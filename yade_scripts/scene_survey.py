"""Survey a preset's scenes over seeds: yade -n -x yade_scripts/scene_survey.py PRESET SEED [SEED ...]

For each seed builds the preset's scene as build_scene.py does (clusters from
library/clusters through load_or_pack, packed and cached when missing; the
scene saved to scenes/<preset>_seed<NN>.npz), then writes
results/scene_survey_<preset>.json with, per seed, the disks, bonds, bonds per
disk, isolated disks, initial mean fragment size <k> = sum k N_k / sum N_k,
largest fragment, <k>, fragments and bonds broken after the first step of a default run of the
scene (a run's first row: bonds made beyond their strength break at once), cell size L and
build time, and the mean and sample standard
deviation (ddof = 1) of each over the seeds. Prints a table.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import scene_survey  # noqa: E402

if __name__ == "__main__":
    scene_survey.main(sys.argv[1:])
