"""Fragments as connected components of the intact bonds, on hand-built graphs."""
import numpy as np
import pytest

from postproc.base.fragments import fragment_labels, fragment_sizes, fragment_stats

# 10 disks: triangle {0,1,2}, chain 3-4-5-6, isolated pair {7,8}, lone disk 9
TRIANGLE_CHAIN_PAIR = np.array([[0, 1], [1, 2], [2, 0],
                                [3, 4], [4, 5], [5, 6],
                                [7, 8]])
EXPECTED_PARTITION = {frozenset({0, 1, 2}), frozenset({3, 4, 5, 6}),
                      frozenset({7, 8}), frozenset({9})}


def partition(labels):
    """The set of disk groups sharing a label (independent of label numbering)."""
    return {frozenset(np.flatnonzero(labels == label).tolist()) for label in np.unique(labels)}


def test_labels_partition_the_disks_into_the_bonded_groups():
    labels = fragment_labels(10, TRIANGLE_CHAIN_PAIR)
    assert labels.shape == (10,)
    assert partition(labels) == EXPECTED_PARTITION


def test_sizes_follow_the_labels():
    labels = fragment_labels(10, TRIANGLE_CHAIN_PAIR)
    sizes = fragment_sizes(labels)
    assert sorted(sizes.tolist()) == [1, 2, 3, 4]
    # sizes are indexed by label
    assert all(sizes[labels[disk]] == size for disk, size in [(0, 3), (5, 4), (8, 2), (9, 1)])


def test_stats_of_the_hand_built_graph():
    stats = fragment_stats(10, TRIANGLE_CHAIN_PAIR)
    assert stats.n_fragments == 4
    assert stats.mean_size == 10 / 4  # exact: one integer division
    assert stats.largest == 4
    assert stats.size_counts.tolist() == [0, 1, 1, 1, 1]  # N_1 .. N_4 each 1
    # <k> = sum k N_k / sum N_k from the histogram agrees with n_disks / n_fragments
    k = np.arange(len(stats.size_counts))
    assert (k @ stats.size_counts) / stats.size_counts.sum() == stats.mean_size
    assert stats.sizes().tolist() == [1, 2, 3, 4]


@pytest.mark.parametrize("empty", [np.empty((0, 2), dtype=int), np.array([], dtype=int), []])
def test_no_bonds_means_every_disk_alone(empty):
    stats = fragment_stats(7, empty)
    assert stats.n_fragments == 7
    assert stats.mean_size == 1.0
    assert stats.largest == 1
    assert stats.size_counts.tolist() == [0, 7]
    assert len(np.unique(fragment_labels(7, empty))) == 7


def test_duplicate_and_reversed_bonds_change_nothing():
    doubled = np.vstack([TRIANGLE_CHAIN_PAIR, TRIANGLE_CHAIN_PAIR[:, ::-1], [[4, 5], [7, 8]]])
    assert partition(fragment_labels(10, doubled)) == EXPECTED_PARTITION
    assert fragment_stats(10, doubled).size_counts.tolist() == [0, 1, 1, 1, 1]


def test_self_bond_does_not_join_anything():
    labels = fragment_labels(3, np.array([[1, 1]]))
    assert partition(labels) == {frozenset({0}), frozenset({1}), frozenset({2})}


@pytest.mark.parametrize("bad", [np.array([[0, 10]]), np.array([[-1, 2]]),
                                 np.array([0, 1, 2]), np.array([[0.0, 1.0]])])
def test_malformed_bonds_are_refused(bad):
    with pytest.raises(ValueError):
        fragment_labels(10, bad)



def test_sorted_and_shuffled_bond_lists_give_the_same_labels():
    """A list sorted by its first column takes the direct CSR path, any other order the
    conversion from pairs: the same graph, so the same labels, number for number."""
    rng = np.random.default_rng(3)
    bonds = np.sort(rng.integers(0, 400, size=(600, 2)), axis=1)
    ordered = bonds[np.lexsort((bonds[:, 1], bonds[:, 0]))]
    shuffled = ordered[rng.permutation(len(ordered))]
    assert not np.all(shuffled[1:, 0] >= shuffled[:-1, 0])
    assert np.array_equal(fragment_labels(400, ordered), fragment_labels(400, shuffled))
