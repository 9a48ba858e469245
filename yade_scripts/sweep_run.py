"""Run one line of a sweep table: yade -n -x yade_scripts/sweep_run.py TABLE LINE

LINE is the line number in the table file (as yade-batch counts). Under
yade-batch (`yade-batch TABLE yade_scripts/sweep_run.py`) both come from the
YADE_BATCH variable instead. Writes the run's input file to
runs/<study>/configs/, builds the scene if it is missing, shears (resuming
if a checkpoint exists) and marks the run folder done. Exit codes as shear.py.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import sweep_run  # noqa: E402

if __name__ == "__main__":
    sweep_run.main(sys.argv[1:])
