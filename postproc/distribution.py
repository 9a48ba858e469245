"""Fragment size distribution P(k) on logarithmic bins of the integers.

Sizes are integers, so every bin is a run of consecutive integers lo..hi and
its width is the number of integers it holds (hi - lo + 1). Small sizes get
one bin per integer until the logarithmic spacing exceeds 1; this avoids the
empty or double-counted bins that real-valued log edges give near k = 1.
"""
from typing import NamedTuple

import numpy as np


class LogBinnedPDF(NamedTuple):
    """P(k) per bin: centres, density per unit k, and samples per bin."""
    centres: np.ndarray
    pdf: np.ndarray
    counts: np.ndarray


def integer_log_bins(k_min, k_max, n_bins_per_decade=5):
    """Inclusive integer bounds (lo, hi) of logarithmic bins covering k_min..k_max.

    Real edges k_min * 10**(i / n_bins_per_decade) are rounded up to integers
    and repeated integers dropped, so no bin is empty of integers.
    """
    if k_min < 1 or k_max < k_min:
        raise ValueError(f"need 1 <= k_min <= k_max, got {k_min}, {k_max}")
    n_edges = int(np.ceil(n_bins_per_decade * np.log10((k_max + 1) / k_min))) + 1
    real_edges = k_min * 10.0 ** (np.arange(n_edges) / n_bins_per_decade)
    # integer lower edges; (1 - 1e-12) keeps a power such as 10.000000000000002
    # from rounding up to 11
    edges = np.unique(np.ceil(real_edges * (1 - 1e-12)).astype(np.int64))
    edges = edges[edges < k_max + 1]
    edges = np.append(edges, k_max + 1)  # closes the last bin at k_max
    return edges[:-1], edges[1:] - 1


def log_binned_pdf(sizes, n_bins_per_decade=5, k_min=1, k_max=None):
    """Histogram of integer sizes on logarithmic bins, as a density per unit k.

    Only sizes in [k_min, k_max] count (k_max defaults to the largest size).
    P is normalised so that sum(P * width) = 1, width being the number of
    integers in the bin. Centres are the geometric mean of the first and last
    integer of each bin, so a one-integer bin sits exactly on its integer.
    Empty bins are kept with P = 0 (drop them with counts > 0 for log plots).
    The relative error of P in a bin is 1 / sqrt(counts).
    """
    sizes = np.asarray(sizes)
    if k_max is None:
        k_max = int(sizes.max()) if sizes.size else k_min
    lo, hi = integer_log_bins(k_min, k_max, n_bins_per_decade)
    inside = sizes[(sizes >= k_min) & (sizes <= k_max)]
    # bin index of each size: the last lower bound not above it
    counts = np.bincount(np.searchsorted(lo, inside, side="right") - 1,
                         minlength=len(lo))
    width = hi - lo + 1
    total = counts.sum()
    pdf = counts / (total * width) if total else np.zeros(len(lo))
    return LogBinnedPDF(np.sqrt(lo * hi.astype(float)), pdf, counts)


def pdf_error(pdf, counts):
    """Poisson error bar of each bin: P / sqrt(count) (nan for empty bins)."""
    counts = np.asarray(counts, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(counts > 0, np.asarray(pdf) / np.sqrt(counts), np.nan)


def pooled_sizes(list_of_size_arrays):
    """All runs' fragment sizes in one integer array."""
    arrays = [np.asarray(a, dtype=np.int64).ravel() for a in list_of_size_arrays]
    return np.concatenate(arrays) if arrays else np.empty(0, dtype=np.int64)
