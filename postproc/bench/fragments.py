"""Benchmark of fragment_stats on a paper-sized bond graph (30 000 disks, ~60 000 bonds).

Run: python3 -m postproc.bench.fragments [--disks N] [--bonds M] [--repeats R]
The graph is a random geometric graph (pairs closer than a radius chosen
for the requested mean number of bonds), which, like a crushed packing,
mixes a giant component with many small fragments near percolation.
"""
import argparse
import time

import numpy as np
from scipy.spatial import cKDTree

from postproc.base.fragments import fragment_stats


def random_bond_graph(n_disks, n_bonds, seed=0):
    """Pairs of uniform random points in a periodic unit square closer than r.

    r is set so that the expected pair count n^2/2 * pi r^2 equals n_bonds.
    """
    rng = np.random.default_rng(seed)
    points = rng.random((n_disks, 2))
    radius = np.sqrt(2.0 * n_bonds / (np.pi * n_disks**2))
    return cKDTree(points, boxsize=1.0).query_pairs(radius, output_type="ndarray")


def time_fragment_stats(n_disks, bonds, repeats):
    """Wall-clock milliseconds of each of `repeats` calls of fragment_stats."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        stats = fragment_stats(n_disks, bonds)
        times.append(1e3 * (time.perf_counter() - start))
    return np.array(times), stats


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--disks", type=int, default=30_000)
    parser.add_argument("--bonds", type=int, default=60_000)
    parser.add_argument("--repeats", type=int, default=50)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    bonds = random_bond_graph(args.disks, args.bonds, args.seed)
    times, stats = time_fragment_stats(args.disks, bonds, args.repeats)
    print(f"fragment_stats: {args.disks} disks, {len(bonds)} bonds -> "
          f"{stats.n_fragments} fragments, <k> = {stats.mean_size:.2f}, largest {stats.largest}")
    print(f"median {np.median(times):.2f} ms over {args.repeats} repeats "
          f"(min {times.min():.2f}, max {times.max():.2f})")
    return float(np.median(times))


if __name__ == "__main__":
    main()
