"""Shear one run: yade -n -x yade_scripts/shear.py RUN.toml

Reads the run file (see materials/run_defaults.toml for every key), refuses bad
input before anything runs, then shears, records and checkpoints into the
run's output folder. Started again, it resumes from the last checkpoint; a
finished run is left alone. Exit codes: 0 done, 2 bad input, 3 numerical failure.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from materials import params  # noqa: E402
from yade_scripts.lib.run import run_config  # noqa: E402


def main():
    if len(sys.argv) != 2:
        print("usage: yade -n -x yade_scripts/shear.py RUN.toml", file=sys.stderr)
        sys.exit(2)
    try:
        config = run_config.load_run_config(sys.argv[1])
    except params.ParameterError as error:
        print(f"shear: {error}", file=sys.stderr)
        sys.exit(2)
    from yade_scripts.lib.run import shear_run
    shear_run.execute_or_exit(shear_run.prepare(config, "shear"), "shear")
    sys.exit(0)


if __name__ == "__main__":
    main()
