"""The paper's claims, quoted, and the rule that turns a measured interval into a verdict on one.

The only typed-in numbers of the reports are here: the paper's own values
(PAPER) and the tolerances that turn its words ("approximately", "near",
"almost") into ranges (TOLERANCES). The verdict rule is written into the
report (VERDICT_RULE).
"""
from dataclasses import dataclass

import numpy as np

from postproc.estimates import LEVEL_TEXT

# The paper's claims (section 3), quoted. Numbers here are the paper's, not ours.
PAPER = {
    "initial_size": {
        "value": 500.0,
        "quote": "the initial value is approximately given by 500, because there exist isolated "
                 "particles even in the initial condition",
        # its scene: 20 clusters of 500 and 20 of 1000 disks (section 2)
        "disks": 20 * 500 + 20 * 1000, "clusters": 40,
    },
    "onset": {"value": 0.5, "quote": "the mean size starts decreasing by around gamma = 0.5"},
    # window: the paper's transient "gamma >~ 0.5", up to its Fig. 4 strain 5 (our reading of Fig. 3)
    "beta": {"range": (0.0, 2.0), "window": (0.5, 5.0),
             "quote": "<k>(gamma) ~ gamma^-beta with 0 <~ beta <~ 2 depending on the magnitude of "
                      "the shear rate in the range 10^-5.0 <= gamma_dot* <= 10^-2.5"},
    "alpha": {"value": 11.0 / 6.0, "strain": 5.0, "k_max": 100, "fast_log_rate": -2.5,
              "quote": "The distribution for k <~ 10^2 is well fitted by a power law ... For the larger "
                       "shear rate (gamma_dot* >~ 10^-2.5), the exponent of the distribution becomes "
                       "larger ... the exponent in the wide shear rate regime is well fitted by -11/6"},
    "stress_strain": {"value": 0.0,
                      "quote": "the global shear stress is almost independent of the shear strain"},
    "kinetic": {"quote": "the kinetic contribution of the stress is much smaller than its collisional "
                         "contribution as far as we have checked"},
    # Fig. 2: (b) at 10^-4, (c) and (d) at 10^-3; read at gamma 1 (the strain its panels show is not in the text)
    "fig2": {"strain": 1.0, "large_log_rate": -4.0, "broken_log_rate": -3.0,
             "quote": "When the shear rate is small (gamma_dot* = 1.0 x 10^-4) ... there exist both large and "
                      "small particles after a sufficiently large shear strain. On the other hand, when the shear "
                      "rate is large (gamma_dot* = 1.0 x 10^-3), almost all macroscopic particles are broken"},
    "non_crushable": {"quote": "After large shear strain, the system behaves as non-crushable granular materials."},
    # at the larger strain the paper states it for the slow rates only ("for gamma_dot* <~ 10^-4")
    "stress_rate": {"value": 2.0, "strains": (0.5, 5.0), "large_strain_max_log_rate": -4.0,
                    "quote": "When the applied shear strain is small, the shear stress shows a weak "
                             "dependence on the shear rate ..., whose shear rate dependence is much "
                             "weaker than the Bagnold scaling ... as the applied shear strain increases, the "
                             "shear stress slightly depends on the shear rate for gamma_dot* <~ 10^-4"},
}

# How the paper's words become ranges (our reading; change them here, the report follows).
TOLERANCES = {
    "approximately": 0.10,   # "approximately 500": within 10 %
    "near_factor": 2.0,      # "by around gamma = 0.5": within a factor 2
    "well_fitted": 0.10,     # "well fitted by 11/6": alpha within 0.1 (11/6 and 2 differ by 0.17)
    "almost": 0.20,          # "almost independent": relative change within 20 %
    "much_weaker": 0.5,      # "much weaker than Bagnold": |slope| at most half of 2
    "much_smaller": 0.2,     # "much smaller than its collisional contribution": kinetic / collisional at most 1/5
    "broken": 0.5,           # a macroscopic particle "broken": no fragment of it keeps half of a small cluster
    # "behaves as non-crushable granular materials" (constant pressure, postproc/studies/pressure.py): the
    # fragmented system's mu within this fraction of the plain disks' at the same P and I, and its phi within
    # "behaves_as_phi" (the plain disks' own mu(I) spans 0.27-0.48 and phi 0.82-0.75 over I 1e-3..0.24)
    "behaves_as_mu": 0.10,
    "behaves_as_phi": 0.01,
}

AGREES, DISAGREES, INCONCLUSIVE, NOT_MEASURED = "agrees", "disagrees", "inconclusive", "not yet measured"
VERDICT_RULE = (
    "Each claim is turned into an allowed range (column *paper*; the tolerances that turn the paper's words "
    "into numbers are listed below). Our value comes with a " + LEVEL_TEXT + " interval: Student-t on the standard error "
    "over runs (n - 1 degrees of freedom) for run averages and fits; for the size-distribution exponent the "
    "union of the percentile interval of a bootstrap over whole runs and the asymptotic (Fisher) interval of "
    "the maximum-likelihood estimate (with few runs the bootstrap alone is too narrow). **agrees**: the whole interval lies inside the "
    "allowed range; **disagrees**: the interval lies entirely outside it; **inconclusive**: it straddles a "
    "boundary, or there is no interval (a single run); **not yet measured**: the study does not reach the "
    "strain the claim needs, or has no data for it. An interval open on one side (an onset some runs never "
    "reached: '>= the last strain') can only disagree or be inconclusive.")


@dataclass
class Claim:
    """One row of the claims table."""
    key: str
    claim: str
    paper: str
    allowed: tuple
    value: float
    interval: tuple
    ours: str
    runs: str
    verdict: str
    log_rate: float = None
    strain: float = None  # the strain the claim is read at, where it names one
    left_censored: bool = False  # every run there by its first record: the value is that record's strain, an upper bound


def verdict(value, interval, allowed):
    """The verdict of VERDICT_RULE for a value, its interval and the allowed range."""
    low, high = interval
    a, b = allowed
    if not np.isfinite(value):
        return NOT_MEASURED
    if np.isnan(low) or np.isnan(high):
        return INCONCLUSIVE + " (no interval)"
    if low >= a and high <= b:
        return AGREES
    if high < a or low > b:
        return DISAGREES
    return INCONCLUSIVE
