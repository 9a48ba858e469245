"""Fragments of the bonded-disk network: connected components of the intact bonds.

A fragment is a set of disks joined by a path of intact bonds; a disk with no
intact bond is a fragment of size 1. The paper's mean fragment size is
<k> = sum_k k N_k / sum_k N_k, which is simply n_disks / n_fragments because
every disk belongs to exactly one fragment.
"""
from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components


def _as_bond_array(bonds, n_disks):
    """The bonds as an (m, 2) integer array, refusing indices outside the disks."""
    bonds = np.asarray(bonds)
    if bonds.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    if bonds.ndim != 2 or bonds.shape[1] != 2:
        raise ValueError(f"bonds must be an (m, 2) array, got shape {bonds.shape}")
    if not np.issubdtype(bonds.dtype, np.integer):
        raise ValueError(f"bonds must hold integer disk indices, got {bonds.dtype}")
    if bonds.min() < 0 or bonds.max() >= n_disks:
        raise ValueError(f"bond indices must lie in [0, {n_disks}), "
                         f"got [{bonds.min()}, {bonds.max()}]")
    return bonds


def fragment_labels(n_disks, bonds):
    """Label each disk with its fragment.

    n_disks: number of disks (isolated disks included).
    bonds: (m, 2) integer array of intact bonded pairs (order and duplicates
        do not matter).
    Returns an int array of length n_disks; labels run from 0 to
    n_fragments - 1.
    """
    bonds = _as_bond_array(bonds, n_disks)
    # A sparse adjacency matrix: duplicate bonds are only more (ignored) weights, and
    # directed=False makes (i, j) and (j, i) the same edge. float weights: connected_components
    # would convert any other type.
    weights = np.ones(len(bonds))
    if len(bonds) and np.all(bonds[1:, 0] >= bonds[:-1, 0]):
        # rows in order (a running scene's bond list is sorted): the CSR arrays directly, half
        # the time of the conversion from (row, column) pairs; the same graph, so the same labels
        indptr = np.zeros(n_disks + 1, dtype=np.int64)
        np.cumsum(np.bincount(bonds[:, 0], minlength=n_disks), out=indptr[1:])
        adjacency = csr_matrix((weights, bonds[:, 1], indptr), shape=(n_disks, n_disks))
    else:
        adjacency = csr_matrix((weights, (bonds[:, 0], bonds[:, 1])), shape=(n_disks, n_disks))
    _, labels = connected_components(adjacency, directed=False)
    return labels.astype(np.int64)


def fragment_sizes(labels):
    """Number of disks in each fragment, indexed by label (for labels 0..n-1)."""
    labels = np.asarray(labels)
    if labels.size == 0:
        return np.empty(0, dtype=np.int64)
    return np.bincount(labels).astype(np.int64)


@dataclass(frozen=True)
class FragmentStats:
    """Summary of one fragment population.

    size_counts[k] is N_k, the number of fragments of exactly k disks
    (length largest + 1, size_counts[0] = 0).
    """
    n_fragments: int
    mean_size: float
    largest: int
    size_counts: np.ndarray

    def sizes(self):
        """The size of every fragment, in increasing order (rebuilt from N_k)."""
        return np.repeat(np.arange(len(self.size_counts)), self.size_counts)


def fragment_stats(n_disks, bonds):
    """Count, mean size <k>, largest size and size histogram N_k of the fragments."""
    sizes = fragment_sizes(fragment_labels(n_disks, bonds))
    n_fragments = len(sizes)
    if n_fragments == 0:
        return FragmentStats(0, float("nan"), 0, np.zeros(1, dtype=np.int64))
    return FragmentStats(
        n_fragments=n_fragments,
        # sum_k k N_k = n_disks, so <k> needs no histogram
        mean_size=n_disks / n_fragments,
        largest=int(sizes.max()),
        size_counts=np.bincount(sizes),
    )
