"""Two clusters thrown at each other: what one collision breaks, against its speed.

The sheared scenes chip their clusters from the first cluster contacts (docs/findings.md); an
impact study isolates that event. Two library clusters (cluster_packing.load_or_pack, as a scene
uses them), their closest gap `gap` apart along x in a periodic cell at rest, are built into a
run's scene (ShearRun.build: the model's materials, engines and bonds) with the cell's velocity
gradient then set to zero; they rest for settle_time (the bonds created beyond their strength
break there), then each is given half the relative speed V towards the other, head-on or with
the second cluster moved across by the impact parameter, and stepped for gap / V + contact_time.
Bonds broken and fragments made are counted from the end of the rest. A case at V = 0 over the
longest window gives each model's floor (bonds that break without an impact). The speed below
which an impact breaks no bond is the largest measured speed at which no case breaks more than
that floor. Every case's counts go to results/impact/impact.json (committed: reports/impact.md
is drawn from it and from the approach speeds of yade_scripts/lib/cli/approach.py).
"""
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from yade import Omega
from yade.minieigenHP import Matrix3, Vector3

from materials import params
from postproc.base import paths
from postproc.base.collisions import threshold
from postproc.base.fragments import fragment_stats
from yade_scripts.lib.run import provenance, shear_run
from yade_scripts.lib.scene import cluster_packing, scene_builder

O = Omega()
SPEC = paths.MATERIALS / "impact.toml"
ARCHIVE = paths.RESULTS / "impact"  # committed: the report redraws from it without YADE
JSON_NAME = "impact.json"
SECOND_SEED_OFFSET = 100  # the second cluster of a pair: another library cluster of the same size
REST_RATE = 1e-12  # a run needs a shear rate; the cell is set at rest after the build


def load_spec(path=SPEC):
    spec = params.read_toml(path)
    for key in ("gap", "dt", "settle_time", "contact_time", "cell_size"):
        if not isinstance(spec.get(key), (int, float)) or spec[key] <= 0:
            raise params.ParameterError(f"{path}: key '{key}' = {spec.get(key)!r} must be a positive number")
    if not spec["speeds"] or min(spec["speeds"]) <= 0:
        raise params.ParameterError(f"{path}: key 'speeds' must list positive speeds")
    known = params.variant_names()
    for name, model in spec["models"].items():
        if model["variant"] not in known:
            raise params.ParameterError(f"{path}: models.{name}.variant = {model['variant']!r} is not a variant")
    return spec


def pair_scene(spec, seed, impact_parameter, path):
    """The two clusters' scene file: their centres on y = L/2, closest gap `gap` apart along x, the
    second moved up by impact_parameter x the mean radius. Returns (scene, the x-separation of the
    centres at contact, the mean radius)."""
    material = params.load_material()
    packing = params.read_toml(paths.PACKING)
    clusters = [cluster_packing.load_or_pack(spec["cluster_disks"], s, material, packing)[0]
                for s in (seed, seed + SECOND_SEED_OFFSET)]
    outer = [float(np.max(np.hypot(*c.positions.T) + c.radii)) for c in clusters]
    mean_radius = 0.5 * sum(outer)
    L = spec["cell_size"] * 2 * max(outer)
    offset = impact_parameter * mean_radius
    # head-on the closest gap is along x; offset, the separation along x that gives it at the nearest disks
    dx = _separation_at_gap(clusters, offset, spec["gap"])
    centres = np.array([[0.5 * L - 0.5 * dx, 0.5 * L], [0.5 * L + 0.5 * dx, 0.5 * L + offset]])
    positions, radii, cluster_id, bonds, shift = [], [], [], [], 0
    for index, cluster in enumerate(clusters):
        positions.append(cluster.positions + centres[index])
        radii.append(cluster.radii)
        cluster_id.append(np.full(len(cluster.radii), index))
        bonds.append(cluster_packing.bonded_pairs(cluster.positions, cluster.radii, material.u) + shift)
        shift += len(cluster.radii)
    radii = np.concatenate(radii)
    bonds = np.sort(np.concatenate(bonds), axis=1)
    metadata = {"spec": {"preset": "impact", "seed": int(seed)}, "material": material.as_dict(), "packing": packing,
                "L": L, "cluster_diameters": [2 * r for r in outer], "cluster_centres": centres.tolist(), "clusters": []}
    scene = scene_builder.Scene(np.concatenate(positions), radii, np.array([material.disk_mass(2 * r) for r in radii]),
                                np.concatenate(cluster_id), bonds[np.lexsort((bonds[:, 1], bonds[:, 0]))], L, metadata)
    scene_builder.save_scene(scene, path)
    return scene, dx, mean_radius


def _separation_at_gap(clusters, offset, gap):
    """The x-distance of the centres at which the closest disks of the two clusters are `gap` apart
    (the second cluster `offset` higher), by bisection on the disks' distances."""
    a, b = clusters
    def closest(dx):
        delta = (b.positions + [dx, offset])[:, None, :] - a.positions[None, :, :]
        return float(np.min(np.hypot(delta[..., 0], delta[..., 1]) - a.radii[None, :] - b.radii[:, None]))
    low, high = 0.0, 4.0 * float(np.max(np.hypot(*a.positions.T))) + 4.0 * gap
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if closest(mid) < gap else (low, mid)
    return high


def run_case(spec, variant, seed, impact_parameter, speed, window):
    """Bonds broken and fragments made in one impact (speed 0: the floor over `window` t0)."""
    with tempfile.TemporaryDirectory(prefix="impact_") as folder:
        scene, _, _ = pair_scene(spec, seed, impact_parameter, Path(folder) / "pair.npz")
        keys = {"scene": str(Path(folder) / "pair.npz"), "shear_rate": REST_RATE, "gamma_max": 1.0, "dt": spec["dt"],
                "variant": variant, "start": "rest", "snapshot_strains": [], "progress_interval_s": 1e9,
                "seed": int(seed), "energy_check_steps": 0}
        run = shear_run.built_in(folder, keys)
        O.cell.velGrad = Matrix3.Zero
        disks = len(O.bodies)
        shear_run.steps(int(round(spec["settle_time"] / spec["dt"])))
        run.registry.refresh()
        bonds_before = len(run.registry.bonds)
        fragments_before = fragment_stats(disks, run.registry.bonds).n_fragments
        for body, cluster in zip(O.bodies, scene.cluster_id):
            body.state.vel = Vector3((0.5 if cluster == 0 else -0.5) * speed, 0, 0)
        steps = int(round(window / spec["dt"]))
        done = 0
        while done < steps:
            chunk = min(run.check_steps, steps - done)
            shear_run.steps(chunk)
            done += chunk
            run.registry.update_if_sheared()
        run.registry.refresh()
        stats = fragment_stats(disks, run.registry.bonds)
        return {"bonds_broken": bonds_before - len(run.registry.bonds), "bonds": bonds_before,
                "fragments_made": stats.n_fragments - fragments_before, "largest_fragment": stats.largest,
                "steps": steps + int(round(spec["settle_time"] / spec["dt"])), "disks": disks}


def cases(spec):
    """(model, variant, seed, impact parameter, speed) of every case, the floors (speed 0) first."""
    out = []
    for name, model in spec["models"].items():
        seeds = model.get("cluster_seeds", spec["cluster_seeds"])
        parameters = model.get("impact_parameters", spec["impact_parameters"])
        speeds = model.get("speeds", spec["speeds"])
        for seed in seeds:
            for b in parameters:
                out += [(name, model["variant"], seed, b, v) for v in [0.0] + list(speeds)]
    return out


def window_of(spec, speed):
    return spec["gap"] / (speed or min(spec["speeds"])) + spec["contact_time"]


def time_left(timed, rest):
    """(seconds left, note): each remaining case's simulated window at its model's measured wall seconds
    per t0 (timed: [(model, window, wall s)], rest: [(model, window)]); a model not timed yet at the
    slowest rate measured so far, with a note that its cost is still a guess."""
    per_t0 = {}
    for model in {m for m, _, _ in timed}:
        mine = [(w, s) for m, w, s in timed if m == model]
        per_t0[model] = sum(s for _, s in mine) / sum(w for w, _ in mine)
    guess = max(per_t0.values()) if per_t0 else 0.0
    untimed = sorted({m for m, _ in rest} - set(per_t0))
    left = sum(w * per_t0.get(m, guess) for m, w in rest)
    return left, (f" ({', '.join(untimed)} not timed yet: at least)" if untimed else "")


def main(argv):
    source = Path(argv[0]) if argv else SPEC
    try:
        spec = load_spec(source)
    except params.ParameterError as error:
        print(f"impact: {error}", file=sys.stderr)
        return 2
    todo = cases(spec)
    rows, floors = [], {}
    for index, (name, variant, seed, b, speed) in enumerate(todo):
        begin = time.time()
        result = run_case(spec, variant, seed, b, speed, window_of(spec, speed))
        if speed == 0:
            floors[name, seed, b] = result["bonds_broken"]
        row = dict(result, model=name, variant=variant, seed=seed, impact_parameter=b, speed=speed,
                   floor=floors[name, seed, b], wall_s=time.time() - begin)
        rows.append(row)
        left, note = time_left([(r["model"], window_of(spec, r["speed"]), r["wall_s"]) for r in rows],
                               [(n, window_of(spec, v)) for n, _, _, _, v in todo[index + 1:]])
        print(f"[{index + 1}/{len(todo)}] {name} seed {seed} b {b:g} V {speed:.3g}: {result['bonds_broken']} bonds "
              f"broken (floor {row['floor']}), {result['fragments_made']} fragments made, {row['wall_s']:.0f} s; "
              f"about {left / 60:.1f} min left{note}", file=sys.stderr, flush=True)
    summary = {}
    for name in spec["models"]:
        mine = [r for r in rows if r["model"] == name]
        below, breaking = threshold(mine)
        summary[name] = {"no_break_below": below, "breaks_from": breaking}
    ARCHIVE.mkdir(parents=True, exist_ok=True)
    target = ARCHIVE / (JSON_NAME if source == SPEC else f"{source.stem}.json")  # another spec: its own file
    target.write_text(json.dumps({"spec": spec, "rows": rows, "summary": summary,
                                  "measured": time.strftime("%Y-%m-%d %H:%M:%S"),
                                  "project_commit": provenance.project_commit()}, indent=1))
    print(f"wrote {target}; {json.dumps(summary)}", file=sys.stderr)
    return 0
