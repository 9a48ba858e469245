"""Threads against speed: yade -n -x yade_scripts/bench_threads.py [PRESET ...] [--rounds R]
   [--threads 1,2]      (make bench-threads)

For each preset (default lite paper), run-loop blocks in processes started with yade -j N for
each N in turn -> results/threads.json. See yade_scripts/lib/bench/threads.py.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import threads  # noqa: E402

if __name__ == "__main__":
    sys.exit(threads.main(sys.argv[1:]))
