"""Where a step goes, per scene: YADE's per-engine timing and the collider's re-sorts.

For each preset, a run is built as ShearRun builds it (10^-2.5, the default dt), warmed
up, then timed over `steps` steps of the bare engine loop with the broken-bond
check (benchmarks.engine_loop's loop) with O.timingEnabled: each engine's share
of the engine time, the collider's runs per 1000 steps, and disk-steps per
second of CPU time (the machine may be shared: shares and counts stay valid).
"""
import os
import tempfile
import time
from pathlib import Path

from yade import Omega, timing
from yade.wrapper import InsertionSortCollider

from yade_scripts.lib import scene_builder, shear_run
from yade_scripts.lib.bench import benchmarks
from yade_scripts.lib.provenance import project_commit

O = Omega()
WARM_STEPS = 200


def profile(preset, steps):
    scene = scene_builder.ensure_scene(preset, 0)
    config = benchmarks.bench_config(scene, Path(tempfile.mkdtemp(prefix="step_profile_")), 10.0)
    run = shear_run.ShearRun(config)
    run.build()

    def engine_steps(count):
        done = 0
        while done < count:
            chunk = min(run.check_steps - run.steps_done() % run.check_steps, count - done)
            shear_run.steps(chunk)
            done += chunk
            if run.steps_done() % run.check_steps == 0:
                run.registry.update_if_sheared()

    engine_steps(WARM_STEPS)
    collider = next(e for e in O.engines if isinstance(e, InsertionSortCollider))
    O.timingEnabled = True
    timing.reset()
    runs_before, cpu = collider.numAction, time.process_time()
    engine_steps(steps)
    cpu = time.process_time() - cpu
    O.timingEnabled = False
    total = sum(e.execTime for e in O.engines)
    return {"preset": preset, "disks": len(O.bodies), "L": run.L, "steps": steps,
            "engine_share": {type(e).__name__: e.execTime / total for e in O.engines},
            "collider_runs_per_1000_steps": 1000 * (collider.numAction - runs_before) / steps,
            "cpu_disk_steps_per_s": len(O.bodies) * steps / cpu, "load_average": os.getloadavg()[0]}


def main(args):
    steps = benchmarks.pop_int_option(args, "--steps", 1000)
    results = [profile(preset, steps) for preset in (args or ["demo", "lite"])]
    for r in results:
        shares = ", ".join(f"{name} {100 * share:.1f} %" for name, share in r["engine_share"].items())
        print(f"{r['preset']}: {r['disks']} disks, L {r['L']:.1f}: {shares}; collider "
              f"{r['collider_runs_per_1000_steps']:.0f} runs per 1000 steps; {r['cpu_disk_steps_per_s']:.3g} "
              f"disk-steps per CPU second (load {r['load_average']:.1f})")
    target = benchmarks.write_json("step_profile.json", {"presets": results, "project_commit": project_commit()})
    print(f"wrote {target}")
    return 0
