"""isolated_survey: the library side of yade_scripts/isolated_survey.py (see its docstring).

Packs fresh clusters (never through the cluster library) with the packer in keep mode, under
packing.toml as it is ("base") or with a variant's generator keys on top, and counts the disks
without a bond: where they sit, how far from their nearest disk, after which gravity stage they
were already isolated, and how many the final dilation makes (isolated before it, raw).
"""
import json
import sys
import time

import numpy as np
from scipy.spatial import cKDTree

from materials import params
from postproc.base import paths
from yade_scripts.lib.scene import cluster_packing

USAGE = "usage: isolated_survey.py VARIANT[,VARIANT...] --seeds S [S ...] [--sizes N [N ...]]"
OUTPUT = paths.RESULTS / "isolated_disks.json"
PAPER_CLUSTERS = {500: 20, 1000: 20}
PAPER_ISOLATED = 20  # "the initial value [of <k>] is approximately 500": 30 000 / 500 fragments - 40

# Generator keys set on top of packing.toml; "base" is the packer as it is.
VARIANTS = {
    "base": {},
    "ring_off_before_last2": {"release_ring_before_stage": 4},
    "ring_off_before_last4": {"release_ring_before_stage": 2},
    "ring_wider3pc_before_last4": {"release_ring_before_stage": 2, "ring_release_widening": 0.03},
    "final_gravity_1e-6": {"gravity_stages": [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6]},
    "two_more_stages_1e-5_1e-6": {"gravity_stages": [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-5, 1.0e-6,
                                                     1.0e-7, 1.0e-8]},
    "one_more_stage_1e-6": {"gravity_stages": [1.0e-3, 1.0e-4, 1.0e-5, 1.0e-6, 1.0e-6, 1.0e-7, 1.0e-8]},
    "stages_x4_steps": {"steps_per_gravity_stage": 8000},
    "stages_x2_steps": {"steps_per_gravity_stage": 4000},
    "stages_x1.5_steps": {"steps_per_gravity_stage": 3000},
    "stages_x1.25_steps": {"steps_per_gravity_stage": 2500},
}


def variant_packing(packing, name):
    return dict(packing, cluster=dict(packing["cluster"], isolated_disks="keep"),
                generator=dict(packing["generator"], **VARIANTS[name]))


def isolated(positions, radii, u):
    bonds = cluster_packing.bonded_pairs(positions, radii, u)
    degree = np.bincount(bonds.ravel(), minlength=len(radii))
    return np.flatnonzero(degree == 0)


def nearest_gap_over_u_dij(positions, radii, i, u):
    tree = cKDTree(positions)
    best = np.inf
    for j in tree.query_ball_point(positions[i], radii[i] + 4 * radii.max()):
        if j != i:
            d_ij = radii[i] + radii[j]
            best = min(best, (np.linalg.norm(positions[j] - positions[i]) - d_ij) / (u * d_ij))
    return float(best)


def survey_one(n_disks, seed, material, packing):
    u = material.u
    seen = {}

    def observe(stage, positions):
        seen[stage] = positions

    start = time.perf_counter()
    raw, radii, diameter = cluster_packing.compact_cluster(n_disks, seed, material, packing, observe)
    cluster = cluster_packing.Cluster(cluster_packing.finish_cluster(raw, radii, u, "keep"), radii, diameter, seed)
    seconds = time.perf_counter() - start
    report = cluster_packing.cluster_report(cluster, u)
    half_D = diameter / 2
    final = isolated(cluster.positions, radii, u)
    # disk -> the first gravity stage after which it was isolated in every later stage (the last attempt's)
    per_stage = {stage: set(isolated(pos, radii, u).tolist()) for stage, pos in sorted(seen.items())
                 if len(pos) == n_disks}
    stages = sorted(per_stage)
    since = {}
    for i in final.tolist():
        first = stages[-1]
        for stage in reversed(stages):
            if i not in per_stage[stage]:
                break
            first = stage
        since[i] = first
    outer = float(np.max(np.hypot(*cluster.positions.T) + radii))
    disks = [{
        "r_over_half_D": float(np.hypot(*cluster.positions[i]) / half_D),
        "depth_d": float(half_D - np.hypot(*cluster.positions[i]) - radii[i]),  # gap to the ring, d
        "gap_over_u_dij": nearest_gap_over_u_dij(cluster.positions, radii, i, u),
        "isolated_since_stage": since[i],
    } for i in final.tolist()]
    return {
        "N": n_disks, "seed": seed, "seconds": seconds, "isolated": report.isolated,
        "isolated_before_dilation": int(len(isolated(raw, radii, u))),
        "isolated_after_stage": {str(s): len(per_stage[s]) for s in stages},
        "max_overlap": report.max_overlap, "packing_fraction": report.packing_fraction,
        "packing_fraction_outer": float(np.sum(radii ** 2) / outer ** 2),
        "bonds_per_disk": report.bonds_per_disk, "disks": disks,
    }


def summary(rows):
    out = {"refused": sum("refused" in row for row in rows)}
    rows = [row for row in rows if "refused" not in row]
    for n_disks in sorted({row["N"] for row in rows}):
        counts = [row["isolated"] for row in rows if row["N"] == n_disks]
        sel = [row for row in rows if row["N"] == n_disks]
        out[str(n_disks)] = {
            "seeds": len(counts), "isolated_mean": float(np.mean(counts)),
            "isolated_min": int(min(counts)), "isolated_max": int(max(counts)),
            "isolated_before_dilation_mean": float(np.mean([r["isolated_before_dilation"] for r in sel])),
            "packing_fraction_mean": float(np.mean([r["packing_fraction_outer"] for r in sel])),
            "max_overlap": float(max(r["max_overlap"] for r in sel)),
            "seconds_mean": float(np.mean([r["seconds"] for r in sel])),
        }
    if all(str(n) in out for n in PAPER_CLUSTERS):
        out["per_paper_scene"] = sum(count * out[str(n)]["isolated_mean"] for n, count in PAPER_CLUSTERS.items())
    disks = [d for row in rows for d in row["disks"]]
    if disks:
        out["fraction_within_2d_of_ring"] = float(np.mean([d["depth_d"] < 2 for d in disks]))
        out["gap_over_u_dij_median"] = float(np.median([d["gap_over_u_dij"] for d in disks]))
        stage_counts = {}
        for d in disks:
            stage_counts[str(d["isolated_since_stage"])] = stage_counts.get(str(d["isolated_since_stage"]), 0) + 1
        out["isolated_since_stage"] = stage_counts
    return out


def parse(argv):
    argv = list(argv)
    if not argv or "--seeds" not in argv:
        raise params.ParameterError(USAGE)
    names = argv.pop(0).split(",")
    unknown = [name for name in names if name not in VARIANTS]
    if unknown:
        raise params.ParameterError(f"unknown variant(s) {unknown}; known: {sorted(VARIANTS)}")
    sizes = [500, 1000]
    at = argv.index("--seeds")
    rest = argv[at + 1:]
    if "--sizes" in rest:
        k = rest.index("--sizes")
        sizes, rest = [int(v) for v in rest[k + 1:]], rest[:k]
    return names, [int(v) for v in rest], sizes


def main(argv):
    names, seeds, sizes = parse(argv)
    material = params.load_material()
    packing = params.read_toml(paths.PACKING)
    results = json.loads(OUTPUT.read_text()) if OUTPUT.exists() else {}
    for name in names:
        rows = []
        for n_disks in sizes:
            for seed in seeds:
                try:
                    row = survey_one(n_disks, seed, material, variant_packing(packing, name))
                except ValueError as refused:  # every compaction above max_overlap_after_compaction
                    rows.append({"N": n_disks, "seed": seed, "refused": str(refused)})
                    print(f"{name:28s} N = {n_disks:4d} seed {seed}: refused ({refused})", flush=True)
                    continue
                rows.append(row)
                print(f"{name:28s} N = {n_disks:4d} seed {seed}: {row['isolated']:3d} isolated "
                      f"({row['isolated_before_dilation']} before the dilation), after stages "
                      f"{row['isolated_after_stage']}, phi {row['packing_fraction_outer']:.4f}, "
                      f"overlap {row['max_overlap']:.2g} d, {row['seconds']:.1f} s", flush=True)
        results[name] = {"generator_keys": VARIANTS[name], "summary": summary(rows), "clusters": rows,
                         "command": f"yade -n -x yade_scripts/isolated_survey.py {name} --seeds "
                                    f"{' '.join(map(str, seeds))} --sizes {' '.join(map(str, sizes))}"}
        print(json.dumps(results[name]["summary"]), flush=True)
        OUTPUT.parent.mkdir(parents=True, exist_ok=True)
        OUTPUT.write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
