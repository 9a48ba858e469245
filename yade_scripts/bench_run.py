"""Cost of recording, fragment counting and checkpointing:
yade -n -x yade_scripts/bench_run.py [PRESET ...] [--dt DT] [--log-rates A,B] [--no-whole-run]

For each preset (default: demo lite; scene seed 0, built if missing) and each
rate of the default study (materials/sweeps/demo.table), times side by side,
interleaved, over the same number of steps: the bare YADE engine loop, the
loop with the broken-bond check (part of the contact model) and the run's loop
(a row every 0.01 in gamma: bond refresh, fragments, stress, health checks).
Each rate is timed over the start of a run (the costliest rows: most bonds,
most breaks), and the fastest rate, where rows are densest, also over a whole
run to gamma 10: what a run pays. Snapshots, sync reloads and checkpoints
happen on a schedule (6 snapshots per run to gamma 10, a sync every sync_steps,
a checkpoint every 600 s): each is timed on the sheared scene and added as its
share of the stepping time between two of them. Writes results/bench_run.json.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace and does not put the repository on sys.path
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from yade_scripts.lib.bench import run_cost  # noqa: E402

if __name__ == "__main__":
    run_cost.main(sys.argv[1:])
