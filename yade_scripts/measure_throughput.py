"""Measure this machine's disk-steps per second: yade -n -x yade_scripts/measure_throughput.py

Shears the demo scene (seed 0, built if missing) for gamma = 0.2 with the
bare engine loop and writes results/throughput.json, which `make plan` uses.
"""
import sys
import tempfile
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from postproc import paths  # noqa: E402
from yade_scripts.lib import scene_builder
from yade_scripts.lib.bench import benchmarks  # noqa: E402

PRESET, SEED, GAMMA = "demo", 0, 0.2


def main():
    scene = scene_builder.ensure_scene(PRESET, SEED)
    folder = Path(tempfile.mkdtemp(prefix="throughput_"))
    seconds, steps, disks, _ = benchmarks.engine_loop(benchmarks.bench_config(scene, folder, GAMMA))
    rate = steps * disks / seconds
    target = benchmarks.write_json("throughput.json", {"disk_steps_per_s": rate, "scene": str(scene.name),
                                                        "steps": steps, "disks": disks, "seconds": seconds})
    print(f"{rate:.3g} disk-steps/s on one core ({disks} disks, {steps} steps) -> {target.relative_to(paths.ROOT)}")
    sys.exit(0)


if __name__ == "__main__":
    main()
