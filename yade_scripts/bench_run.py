"""Cost of recording, fragment counting and checkpointing: yade -n -x yade_scripts/bench_run.py [PRESET ...]

For each preset (default: demo lite; scene seed 0, built if missing), times
side by side the bare YADE engine loop, the loop with the broken-bond check
(part of the contact model) and the full run (recording every 0.01 in gamma,
fragment counting, a snapshot, a checkpoint at every sync point), at
gamma_dot* = 10^-2.5, and writes results/bench_run.json.
"""
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from postproc import paths  # noqa: E402
from yade_scripts import benchmarks, sweep_run  # noqa: E402

GAMMA = {"demo": 0.5, "lite": 0.1}


def main():
    presets = sys.argv[1:] or ["demo", "lite"]
    report = {}
    for preset in presets:
        scene = sweep_run.ensure_scene(preset, 0)
        results = benchmarks.measure(scene, GAMMA.get(preset, 0.1), repeats=3)
        engine, model, full = (results[k]["seconds"] for k in ("engine_only", "model", "full_run"))
        results["overhead_vs_model"] = full / model - 1
        results["overhead_vs_engine_only"] = full / engine - 1
        report[preset] = results
        print(f"{preset}: engine {engine:.2f} s, with bond checks {model:.2f} s, full run {full:.2f} s: "
              f"recording+fragments+checkpoints cost {100 * results['overhead_vs_model']:+.1f} % "
              f"({100 * results['overhead_vs_engine_only']:+.1f} % over the bare engine loop)", flush=True)
    target = benchmarks.write_json("bench_run.json", report)
    print(f"wrote {target.relative_to(paths.ROOT)}")
    sys.exit(0)


if __name__ == "__main__":
    main()
