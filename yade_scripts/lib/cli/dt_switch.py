"""Switching the time step during a run: does a run that starts at a small dt and goes on at a
larger one keep the small dt's bonds and <k>?

Each case is the run's scene, engines and start (ShearRun.build: the default variant, the
rigid_clusters start, the switch-on step) stepped in blocks of the variant's broken-bond check
(its registry update between blocks, as the run loop does), at dt_start until gamma reaches
switch_gamma and at dt after it; at every record_interval in gamma the registry is made exact
(as a record does) and the broken fraction (against the bonds at the first record, as a
timeseries' row 0) and <k> of the intact bonds are taken. The cases of materials/dt_switch.toml
run one after another in this process -> results/<spec's name>.json and a table on stdout.
"""
import json
import sys
import tempfile
import time
from pathlib import Path

from yade import Omega

from materials import params
from postproc.base import paths
from postproc.base.fragments import fragment_stats
from yade_scripts.lib.run import provenance, run_config, shear_run
from yade_scripts.lib.scene import scene_builder

O = Omega()
SPEC = paths.MATERIALS / "dt_switch.toml"


def load_spec(path=SPEC):
    spec = params.read_toml(path)
    cases = [(dt, None, dt) for dt in spec["constant_dt"]] + [tuple(s) for s in spec["switches"]]
    for dt_start, switch, dt in cases:
        if min(dt_start, dt) <= 0 or (switch is not None and switch <= 0):
            raise params.ParameterError(f"{path}: time steps and switch strains must be positive ({dt_start}, {switch}, {dt})")
    return spec, cases


def run_case(scene, spec, dt_start, switch, dt):
    """[(gamma, broken fraction, <k>)] at each record of one case."""
    rate = 10 ** spec["log_rate"]
    with tempfile.TemporaryDirectory(prefix="dt_switch_") as folder:
        # the run file only builds the scene: its dt is the start's; stability_fraction 1 lets the
        # case step at dt above the default guard's half of the critical step, as a switch would
        keys = {"scene": str(scene), "shear_rate": rate, "gamma_max": spec["gamma_max"], "dt": dt_start,
                "record_interval": spec["record_interval"], "snapshot_strains": [], "progress_interval_s": 1e9,
                "stability_fraction": 1.0, "seed": spec["seed"]}
        run = shear_run.built_in(folder, keys)
        limit = run_config.stability_limit(run.material, scene, keys["stability_fraction"], run.variant)[0]
        if dt > limit:
            raise params.ParameterError(f"dt {dt} is above the scene's critical step {limit:.3g} t0")
        run.registry.refresh()
        first, disks, check = len(run.registry.bonds), len(O.bodies), run.check_steps
        rows, next_row = [], spec["record_interval"]
        while run.gamma() < spec["gamma_max"] - 1e-9:
            O.dt = dt_start if switch is not None and run.gamma() < switch - 1e-12 else dt
            shear_run.steps(check)
            run.registry.update_if_sheared()
            if run.gamma() >= next_row - 0.5 * check * rate * O.dt:
                run.registry.refresh()
                bonds = run.registry.bonds
                rows.append((run.gamma(), (first - len(bonds)) / first, fragment_stats(disks, bonds).mean_size))
                next_row += spec["record_interval"]
        return rows


def label(dt_start, switch, dt):
    return f"dt {dt:g}" if switch is None else f"dt {dt_start:g} to gamma {switch:g}, then {dt:g}"


def main(argv):
    source = Path(argv[0]) if argv else SPEC
    try:
        spec, cases = load_spec(source)
        scene = scene_builder.ensure_scene(spec["preset"], spec["seed"])
    except params.ParameterError as error:
        print(f"dt_switch: {error}", file=sys.stderr)
        return 2
    results = []
    for dt_start, switch, dt in cases:
        start = time.time()
        rows = run_case(scene, spec, dt_start, switch, dt)
        results.append({"dt_start": dt_start, "switch_gamma": switch, "dt": dt, "wall_s": time.time() - start,
                        "rows": [{"gamma": g, "broken_fraction": f, "mean_fragment_size": k} for g, f, k in rows]})
        print(f"{label(dt_start, switch, dt):36s} " + "  ".join(f"{g:.3f}: {f:.3%} <k> {k:.0f}" for g, f, k in rows),
              flush=True)
    paths.RESULTS.mkdir(exist_ok=True)
    target = paths.RESULTS / f"{source.stem}.json"
    target.write_text(json.dumps({"spec": spec, "cases": results, "measured": time.strftime("%Y-%m-%d %H:%M:%S"),
                                  "project_commit": provenance.project_commit()}, indent=1))
    print(f"wrote {target}", file=sys.stderr)
    return 0
