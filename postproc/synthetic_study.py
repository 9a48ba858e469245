"""A synthetic study with exactly known values, in the run-folder format (postproc/base/runfolder.py).

write_synthetic_study writes run folders as yade_scripts/lib/run/shear_run.py does
(run.json, timeseries.csv, snapshots/gamma_<g>.npz, cluster_id.npy), every
name taken from postproc.base.runfolder, with curves whose beta, stress slope and
fragment exponent are known (see its docstring). The tests build their small
studies with it; postproc/bench/figures.py (make bench-figures) builds a
paper-sized one. YADE-free.
"""
import json
from pathlib import Path

import numpy as np

from postproc.base.runfolder import SNAPSHOT_KEYS, TIMESERIES_COLUMNS, RunFolder
from postproc.powerlaw import sample_discrete_powerlaw

MEAN_DISK_AREA = 1.162       # d^2, disks of d and 1.4 d in number ratio 1:1 (materials/paper.toml: the two sizes)
AREA_FRACTION = 0.64         # disk area / cell area: 0.8 inside clusters x 0.8 of clusters
SHEAR_STRESS_PREFACTOR = 1e-3  # -Pxy = prefactor * rate^STRESS_RATE_EXPONENT
STRESS_RATE_EXPONENT = 0.5
ONSET = 0.5                  # <k> is constant up to here, then falls as gamma^-1 (beta = 1)
FRAGMENT_EXPONENT = 11 / 6   # snapshot fragment sizes are drawn from k^-11/6 on 1..100


def mean_size_curve(gamma, initial):
    """The synthetic <k>: initial up to ONSET, then initial * ONSET / gamma (beta = 1 exactly)."""
    gamma = np.asarray(gamma, dtype=float)
    return initial * np.where(gamma <= ONSET, 1.0, ONSET / np.maximum(gamma, ONSET))


def seed_factor(seed):
    """A run-to-run spread: a constant factor per seed (logs shift, exponents do not change)."""
    return 1.0 + 0.02 * (seed % 5 - 2)


def synthetic_timeseries(rate, seed, n_rows, gamma_max, n_disks, n_clusters, rng, stress_noise):
    gamma = np.linspace(0.0, gamma_max, n_rows)
    mean_k = mean_size_curve(gamma, n_disks / n_clusters) * seed_factor(seed)
    shear = SHEAR_STRESS_PREFACTOR * rate ** STRESS_RATE_EXPONENT * seed_factor(seed)
    pxy = -shear * (1.0 + stress_noise * rng.standard_normal(n_rows))
    columns = {
        "step": np.round(gamma / (rate * 0.05)).astype(np.int64), "gamma": gamma, "time": gamma / rate,
        "Pxx": 2 * shear * np.ones(n_rows), "Pyy": 2 * shear * np.ones(n_rows), "Pxy": pxy,
        "Pxy_kinetic": 0.01 * pxy, "intact_bonds": np.round(2 * n_disks * mean_k / mean_k[0]).astype(np.int64),
        "fragments": np.round(n_disks / mean_k).astype(np.int64), "mean_fragment_size": mean_k,
        "largest_fragment": np.round(mean_k).astype(np.int64), "kinetic_energy": 1e-3 * np.ones(n_rows),
        "contact_number": 4.0 * np.ones(n_rows), "bonds_broken": np.zeros(n_rows, dtype=np.int64),
        "max_overlap": 0.01 * np.ones(n_rows),
    }
    return columns


def write_timeseries(path, columns):
    with open(path, "w") as handle:
        handle.write(",".join(TIMESERIES_COLUMNS) + "\n")
        rows = zip(*(columns[c] for c in TIMESERIES_COLUMNS))
        handle.writelines(",".join(repr(v.item()) for v in row) + "\n" for row in rows)


def chain_bonds(sizes):
    """Bonds joining consecutive disks into chains of the given sizes, from disk 0 on."""
    total = int(np.sum(sizes))
    joined = np.ones(max(total - 1, 0), dtype=bool)
    starts = np.cumsum(sizes) - sizes
    joined[starts[1:] - 1] = False          # no bond into the first disk of a fragment
    first = np.flatnonzero(joined)
    return np.column_stack([first, first + 1]).astype(np.int64)


def synthetic_snapshot(gamma, row, n_disks, n_clusters, L, rng):
    """Arrays of a snapshot: random disks, power-law fragments, disk_stress summing to the row's tensor."""
    sizes = sample_discrete_powerlaw(FRAGMENT_EXPONENT, 1, 100, n_disks, rng)
    sizes = sizes[np.cumsum(sizes) <= n_disks]
    bonds = chain_bonds(sizes)
    fragment_id = np.repeat(np.arange(len(sizes) + n_disks - sizes.sum()),
                            np.concatenate([sizes, np.ones(n_disks - sizes.sum(), dtype=np.int64)]))
    radii = np.where(np.arange(n_disks) % 2 == 0, 0.5, 0.7)
    positions = rng.random((n_disks, 2)) * L
    stress = rng.standard_normal((n_disks, 3))
    target = np.array([row["Pxx"], row["Pyy"], row["Pxy"]]) * L ** 2
    stress += (target - stress.sum(axis=0)) / n_disks    # columns sum to S P exactly (up to rounding)
    velocities = 1e-3 * rng.standard_normal((n_disks, 2))
    snapshot = {
        "target_gamma": gamma, "gamma": gamma, "time": row["time"], "L": L, "cell_shear": 0.0,
        "positions": positions, "positions_raw": positions, "radii": radii, "masses": (2 * radii) ** 2,
        "cluster_id": (np.arange(n_disks) * n_clusters // n_disks).astype(np.int64),
        "fragment_id": fragment_id, "velocities": velocities, "fluctuation_velocities": velocities,
        "angular_velocities": 1e-3 * rng.standard_normal(n_disks), "disk_stress": stress, "bonds": bonds,
    }
    assert set(snapshot) == set(SNAPSHOT_KEYS), "a snapshot holds the format's arrays, no more, no fewer"
    return snapshot


def write_synthetic_study(study_dir, log_rates=(-3.5, -3.0, -2.5), seeds=range(10), n_disks=30_000,
                          n_clusters=40, n_rows=1000, gamma_max=10.0, snapshot_strains=(0.0, 0.5, 1.0, 5.0, 10.0),
                          preset="synthetic", stress_noise=0.3, status="finished", dt=0.05):
    """Run folders with known values under study_dir; returns their paths.

    Known exactly: <k>(gamma) = (n_disks / n_clusters) * seed_factor(seed) up
    to gamma = 0.5, then falls as gamma^-1 (beta = 1 for every run and their
    mean); -Pxy = 1e-3 * rate^0.5 * seed_factor(seed), times (1 + noise) per
    row, so its log-log slope against the rate is 0.5 and it does not depend
    on gamma; snapshot fragments are chains with sizes drawn from k^-11/6 on
    1..100. Every run of one seed shares its scene file name, as real runs do. A dt other than
    0.05 is in the folder names, so that two time steps of one cell can share a study folder.
    """
    study_dir = Path(study_dir)
    study_dir.mkdir(parents=True, exist_ok=True)
    L = float(np.sqrt(n_disks * MEAN_DISK_AREA / AREA_FRACTION))
    folders = []
    for log_rate in log_rates:
        rate = 10.0 ** log_rate
        for seed in seeds:
            rng = np.random.default_rng([int(round(-100 * log_rate)), seed])
            folder = study_dir / (f"{preset}_rate{log_rate:g}_seed{seed:02d}" + ("" if dt == 0.05 else f"_dt{dt:g}"))
            files = RunFolder(folder)
            files.snapshots.mkdir(parents=True, exist_ok=True)
            columns = synthetic_timeseries(rate, seed, n_rows, gamma_max, n_disks, n_clusters, rng, stress_noise)
            write_timeseries(files.timeseries, columns)
            for strain in snapshot_strains:
                if strain > gamma_max:
                    continue
                i = int(np.argmin(np.abs(columns["gamma"] - strain)))
                row = {k: columns[k][i] for k in ("Pxx", "Pyy", "Pxy", "time")}
                snapshot = synthetic_snapshot(strain, row, n_disks, n_clusters, L, rng)
                np.savez_compressed(files.snapshot(strain), **snapshot)
            np.save(files.cluster_id, (np.arange(n_disks) * n_clusters // n_disks).astype(np.int64))
            info = {
                "config": {"scene": f"scenes/{preset}_seed{seed:02d}.npz", "shear_rate": rate,
                           "gamma_max": gamma_max, "output": str(folder), "seed": seed,
                           "material": "materials/paper.toml", "variant": "synthetic", "dt": dt,
                           "start": "rigid_clusters", "record_interval": gamma_max / (n_rows - 1),
                           "snapshot_strains": list(snapshot_strains)},
                "seed": seed, "status": status, "yade_version": "synthetic", "project_commit": "synthetic",
                "started": "2000-01-01T00:00:00+00:00", "finished": "2000-01-01T01:00:00+00:00",
                "wall_time_s": 60.0 * (1 + seed), "steps_total": int(columns["step"][-1]),
                "steps_done": int(columns["step"][-1]), "gamma_reached": gamma_max,
            }
            files.run_json.write_text(json.dumps(info, indent=1))
            folders.append(folder)
    return folders
