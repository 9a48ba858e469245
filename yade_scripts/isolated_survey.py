"""Isolated disks of the packer in keep mode: yade -n -x yade_scripts/isolated_survey.py VARIANT[,...] --seeds S ... [--sizes N ...]

Packs fresh clusters (default N = 500 and 1000) per seed under packing.toml ("base") or a variant
of its generator (yade_scripts/lib/scene/isolated_survey.VARIANTS), counts the disks without a
bond, where they sit and their gap to the nearest disk, and writes results/isolated_disks.json.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.scene import isolated_survey  # noqa: E402

if __name__ == "__main__":
    isolated_survey.main(sys.argv[1:])
