"""scene_survey: the library side of yade_scripts/scene_survey.py (see its docstring)."""
import json
import math
import sys
import tempfile
import time

import numpy as np

from materials import params
from postproc.base import paths
from yade_scripts.lib.scene import scene_builder

USAGE = "usage: scene_survey.py PRESET SEED [SEED ...]"
COLUMNS = (  # key in the row, header, format
    ("seed", "seed", "{:>4d}"),
    ("disks", "disks", "{:>6d}"),
    ("clusters", "clusters", "{:>8d}"),
    ("bonds", "bonds", "{:>6d}"),
    ("bonds_per_disk", "bonds/disk", "{:>10.4f}"),
    ("isolated_disks", "isolated", "{:>8d}"),
    ("initial_mean_fragment_size", "<k>", "{:>7.1f}"),
    ("fragments", "fragments", "{:>9d}"),
    ("first_step_mean_fragment_size", "<k> 1 step", "{:>10.1f}"),
    ("first_step_bonds_broken", "broken", "{:>6d}"),
    ("largest_fragment", "largest", "{:>7d}"),
    ("L", "L/d", "{:>8.3f}"),
    ("build_seconds", "build s", "{:>7.1f}"),
    ("clusters_packed", "packed", "{:>6d}"),
)
STATISTICS = ("disks", "bonds", "bonds_per_disk", "isolated_disks", "initial_mean_fragment_size", "fragments",
              "first_step_mean_fragment_size", "first_step_fragments", "first_step_bonds_broken",
              "largest_fragment", "L", "build_seconds")
# the run whose first step is read (a default run of the scene; the bonds made beyond their strength break
# in it, at any rate): the rate only sets the flow the clusters start in
FIRST_STEP_LOG_RATE = -3.0


def output_file(preset):
    return paths.RESULTS / f"scene_survey_{preset}.json"


def parse(argv):
    if len(argv) < 2:
        raise params.ParameterError(USAGE)
    try:
        seeds = [int(value) for value in argv[1:]]
    except ValueError:
        raise params.ParameterError(f"seeds must be integers ({USAGE})") from None
    if len(set(seeds)) != len(seeds):
        raise params.ParameterError(f"seeds must be distinct, got {' '.join(argv[1:])}")
    return argv[0], seeds


def survey_seed(spec, material, packing):
    counts = {"packed": 0, "cached": 0}

    def progress(message):
        counts["cached" if message.endswith("(cached)") else "packed"] += 1
        print(f"  seed {spec.seed}: {message}", file=sys.stderr, flush=True)

    start = time.perf_counter()
    scene = scene_builder.build_scene(spec, material, packing, progress=progress)
    seconds = time.perf_counter() - start
    out = paths.scene_file(spec.preset, spec.seed)
    scene_builder.save_scene(scene, out)
    summary = scene_builder.scene_summary(scene)
    row = {"seed": spec.seed, **summary, **first_step(out, spec.seed), "build_seconds": seconds,
           "clusters_packed": counts["packed"], "clusters_cached": counts["cached"],
           "scene_file": str(out.relative_to(paths.ROOT))}
    return {key: (value.item() if isinstance(value, np.generic) else value) for key, value in row.items()}


def first_step(scene_path, seed):
    """<k>, fragments and bonds broken after the first step of a default run of the scene (what a run's
    first row records: bonds made beyond their strength break at once)."""
    from yade_scripts.lib.run import shear_run   # YADE itself: only here, where a run is stepped
    with tempfile.TemporaryDirectory(prefix="scene_survey_") as folder:
        keys = {"scene": str(scene_path), "shear_rate": 10.0 ** FIRST_STEP_LOG_RATE, "gamma_max": 0.01,
                "snapshot_strains": [], "progress_interval_s": 1e9, "seed": int(seed)}
        run = shear_run.built_in(folder, keys)
        before = len(run.registry.bonds)
        run.steps(1)
        run.registry.refresh()
        stats = run.fragment_stats()
        return {"first_step_mean_fragment_size": float(stats.mean_size), "first_step_fragments": int(stats.n_fragments),
                "first_step_bonds_broken": int(before - len(run.registry.bonds))}


def statistics(rows):
    stats = {}
    for key in STATISTICS:
        values = np.array([row[key] for row in rows], dtype=float)
        stats[key] = {"mean": float(values.mean()),
                      "std": float(values.std(ddof=1)) if len(values) > 1 else None}
    return stats


def print_table(preset, rows, stats):
    print(f"\nscene survey: preset {preset}, {len(rows)} seed(s)")
    widths = [len(fmt.format(0 if "d}" in fmt else 0.0)) for _, _, fmt in COLUMNS]
    print("  ".join(header.rjust(width) for (_, header, _), width in zip(COLUMNS, widths)))
    for row in rows:
        print("  ".join(fmt.format(row[key]) for key, _, fmt in COLUMNS))
    for label in ("mean", "std"):
        cells = []
        for (key, _, fmt), width in zip(COLUMNS, widths):
            value = stats.get(key, {}).get(label) if key in stats else None
            if key == "seed":
                cells.append(label.rjust(width))
            elif value is None or (isinstance(value, float) and math.isnan(value)):
                cells.append("-".rjust(width))
            else:
                cells.append(fmt.replace("d}", ".1f}").format(value))
        print("  ".join(cells))


def main(argv):
    try:
        preset, seeds = parse(argv)
        specs = [scene_builder.load_spec(preset, seed) for seed in seeds]  # every seed checked before any build
        material = params.load_material()
        packing = params.read_toml(paths.PACKING)
        rows = []
        for spec in specs:
            print(f"scene_survey: {preset} seed {spec.seed}", file=sys.stderr, flush=True)
            rows.append(survey_seed(spec, material, packing))
            print(f"scene_survey: {preset} seed {spec.seed} built in {rows[-1]['build_seconds']:.1f} s "
                  f"({rows[-1]['clusters_packed']} clusters packed), <k> = "
                  f"{rows[-1]['initial_mean_fragment_size']:.1f}", file=sys.stderr, flush=True)
    except (params.ParameterError, ValueError) as error:
        print(f"scene_survey: {error}", file=sys.stderr)
        sys.exit(2)
    stats = statistics(rows)
    result = {"preset": preset, "seeds": seeds, "spec": {k: v for k, v in vars(specs[0]).items() if k != "seed"},
              "packing": packing, "material": material.as_dict(), "per_seed": rows, "statistics": stats,
              "std": "sample standard deviation over seeds (ddof = 1)"}
    out = output_file(preset)
    paths.RESULTS.mkdir(exist_ok=True)
    tmp = out.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(result, indent=1))
    tmp.replace(out)
    print_table(preset, rows, stats)
    print(f"wrote {out.relative_to(paths.ROOT)}")
    sys.exit(0)

