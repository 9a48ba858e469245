"""Sweep tables for three executors: python3 yade_scripts/sweep.py {makefile,sbatch,summary,plan,names} TABLE [...]

makefile writes runs/<study>/sweep.mk (make -j), sbatch runs/<study>/sweep.sbatch (a SLURM
job array), summary lists done / failed / missing / stale runs, plan prints steps, core-hours
and disk, names prints each line's run folder (make archive packs only those). See
yade_scripts/lib/cli/sweep.py and yade_scripts/lib/sweeps/. Exit codes: 0 done, 1 not all done (summary), 2 bad table.
"""
import sys
from pathlib import Path

# run as a script, this file does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.cli import sweep  # noqa: E402

if __name__ == "__main__":
    sys.exit(sweep.main())
