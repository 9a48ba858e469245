"""Cost of recording, fragment counting and checkpointing: yade -n -x yade_scripts/bench_run.py [PRESET ...]

For each preset (default: demo lite; scene seed 0, built if missing), at
gamma_dot* = 10^-2.5 (the most rows per step), times side by side the bare
YADE engine loop, the loop with the broken-bond check (part of the contact
model) and the run's loop (a row every 0.01 in gamma: bond refresh, fragments,
stress, health checks). Snapshots, sync reloads and checkpoints happen on a
schedule (6 snapshots per run to gamma 10, a sync every ~5000 steps, a
checkpoint every 600 s): each is timed on the sheared scene and added as its
share of the stepping time between two of them. Writes results/bench_run.json.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

import tempfile  # noqa: E402

from materials import params  # noqa: E402
from postproc import paths  # noqa: E402
from yade_scripts import benchmarks, sweep_run  # noqa: E402

GAMMA = {"demo": 0.5, "lite": 0.2}


def main():
    presets = sys.argv[1:] or ["demo", "lite"]
    report = {}
    for preset in presets:
        scene = sweep_run.ensure_scene(preset, 0)
        results = benchmarks.measure(scene, GAMMA.get(preset, 0.1), repeats=3)
        engine, model, full = (results[k]["seconds"] for k in ("engine_only", "model", "full_run"))
        events = benchmarks.event_costs(benchmarks.bench_config(scene, Path(tempfile.mkdtemp(prefix="bench_")), 0.02))
        seconds_per_step = model / results["model"]["steps"]
        shares = benchmarks.amortized_overhead(seconds_per_step, events, params.read_toml(paths.RUN_DEFAULTS))
        rows = full / model - 1
        results.update(event_seconds=events, event_overhead=shares, rows_overhead_vs_model=rows,
                       overhead_vs_model=rows + sum(shares.values()),
                       overhead_vs_engine_only=(full + model * sum(shares.values())) / engine - 1)
        report[preset] = results
        print(f"{preset}: engine {engine:.2f} s, with bond checks {model:.2f} s, with rows {full:.2f} s "
              f"({100 * rows:+.1f} %); snapshot {events['snapshot']:.3f} s ({100 * shares['snapshot']:+.2f} %), "
              f"sync {events['sync']:.3f} s ({100 * shares['sync']:+.2f} %), checkpoint {events['checkpoint']:.3f} s "
              f"({100 * shares['checkpoint']:+.3f} %): recording+fragments+checkpoints cost "
              f"{100 * results['overhead_vs_model']:+.1f} % ({100 * results['overhead_vs_engine_only']:+.1f} % over "
              f"the bare engine loop)", flush=True)
    target = benchmarks.write_json("bench_run.json", report)
    print(f"wrote {target.relative_to(paths.ROOT)}")
    sys.exit(0)


if __name__ == "__main__":
    main()
