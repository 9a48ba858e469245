"""The speeds at which clusters first touch in a sheared scene, for the impact study.

A default run of the preset's scene (ShearRun.build: the run's model, dt and rigid_clusters start)
is stepped to gamma_max; every check_steps steps the real interactions are scanned for pairs of
disks of two different clusters. At the first such contact of a pair of clusters its normal
approach speed is taken: the relative velocity of the two clusters' centres of mass (the image's
shear-flow velocity added across the periodic boundary), projected on the contact's branch,
positive when they close. In units of d gamma_dot the speeds are the flow's, so the rates of the
spec should agree; the impact study's threshold speed over their median gives the rate below
which a first contact breaks no bond. -> results/impact/approach.json.
"""
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from yade import Omega

from materials import params
from yade_scripts.lib.cli import impact
from yade_scripts.lib.run import provenance, shear_run
from yade_scripts.lib.scene import scene_builder

O = Omega()
JSON_NAME = "approach.json"


def first_contacts(preset, seed, log_rate, gamma_max, check_steps):
    """[(gamma, cluster a, cluster b, approach speed in d/t0)] of every pair's first contact."""
    scene_path = scene_builder.ensure_scene(preset, seed)
    scene = scene_builder.load_scene(scene_path)
    rate = 10 ** log_rate
    with tempfile.TemporaryDirectory(prefix="approach_") as folder:
        keys = {"scene": str(scene_path), "shear_rate": rate, "gamma_max": gamma_max, "snapshot_strains": [],
                "progress_interval_s": 1e9, "seed": int(seed)}
        run = shear_run.built_in(folder, keys)
        cluster = np.asarray(scene.cluster_id)
        masses = np.asarray(scene.masses)
        clusters = int(cluster.max()) + 1
        seen, found = set(), []
        while run.gamma() < gamma_max:
            shear_run.steps(check_steps)
            new = []
            for inter in O.interactions:
                if not inter.isReal:
                    continue
                a, b = cluster[inter.id1], cluster[inter.id2]
                if a != b and (min(a, b), max(a, b)) not in seen:
                    seen.add((min(a, b), max(a, b)))
                    new.append(inter)
            if new:
                found += [(run.gamma(), *speed) for speed in approach_speeds(new, cluster, masses, clusters)]
        return found


def approach_speeds(interactions, cluster, masses, clusters):
    """(cluster a, cluster b, normal approach speed) of each interaction's cluster pair."""
    vel = np.array([[b.state.vel[0], b.state.vel[1]] for b in O.bodies])
    pos = np.array([[b.state.pos[0], b.state.pos[1]] for b in O.bodies])
    weight = np.bincount(cluster, weights=masses, minlength=clusters)
    centre_vel = np.column_stack([np.bincount(cluster, weights=masses * vel[:, k], minlength=clusters)
                                  for k in range(2)]) / weight[:, None]
    h, g = O.cell.hSize, O.cell.velGrad
    out = []
    for inter in interactions:
        cell = inter.cellDist
        shift = np.array([h[0, 0] * cell[0] + h[0, 1] * cell[1], h[1, 0] * cell[0] + h[1, 1] * cell[1]])
        branch = pos[inter.id2] + shift - pos[inter.id1]
        normal = branch / np.linalg.norm(branch)
        image_vel = np.array([g[0, 0] * shift[0] + g[0, 1] * shift[1], g[1, 0] * shift[0] + g[1, 1] * shift[1]])
        a, b = int(cluster[inter.id1]), int(cluster[inter.id2])
        relative = centre_vel[b] + image_vel - centre_vel[a]
        out.append((a, b, float(-relative @ normal)))
    return out


def main(argv):
    source = Path(argv[0]) if argv else impact.SPEC
    try:
        spec = params.read_toml(source)["approach"]
    except (params.ParameterError, KeyError) as error:
        print(f"approach: {source}: no [approach] table ({error})", file=sys.stderr)
        return 2
    material = params.load_material()
    rows = []
    for log_rate in spec["log_rates"]:
        for seed in spec["seeds"]:
            begin = time.time()
            found = first_contacts(spec["preset"], seed, log_rate, spec["gamma_max"], spec["check_steps"])
            rate = 10 ** log_rate
            rows += [{"log_rate": log_rate, "seed": seed, "gamma": g, "clusters": [a, b], "speed": v,
                      "speed_over_d_rate": v / (material.diameter_small * rate)} for g, a, b, v in found]
            units = np.array([r["speed_over_d_rate"] for r in rows if r["log_rate"] == log_rate and r["seed"] == seed])
            closing = units[units > 0]
            print(f"{spec['preset']} seed {seed} 10^{log_rate}: {len(found)} first contacts to gamma "
                  f"{spec['gamma_max']}, {len(closing)} closing at a median "
                  f"{np.median(closing) if len(closing) else float('nan'):.3g} d gamma_dot "
                  f"({time.time() - begin:.0f} s)", file=sys.stderr, flush=True)
    impact.ARCHIVE.mkdir(parents=True, exist_ok=True)
    target = impact.ARCHIVE / JSON_NAME
    target.write_text(json.dumps({"spec": spec, "rows": rows, "measured": time.strftime("%Y-%m-%d %H:%M:%S"),
                                  "project_commit": provenance.project_commit()}, indent=1))
    print(f"wrote {target}", file=sys.stderr)
    return 0
