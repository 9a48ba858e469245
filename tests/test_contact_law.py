"""Pair-level contact-law checks, run in YADE for every variant of materials/variants.toml.

Tolerances and their reasons are in materials/contact_checks.toml; each check
compares a force or velocity measured in YADE with the paper's value, or, where
a stock law cannot give the paper's (restitution), with the value an
independent integration of that law's own force model gives.
"""
import pytest

from materials import params
from yade_scripts.lib.checks import pair_checks

pytestmark = [pytest.mark.yade]


@pytest.mark.parametrize("variant_name", params.variant_names(pair_checked=True))
@pytest.mark.parametrize("check_name", list(pair_checks.ALL_CHECKS))
def test_pair_check(check_name, variant_name, material, checks_config):
    variant = params.load_variant(variant_name)
    results = pair_checks.ALL_CHECKS[check_name](material, variant, checks_config)
    assert results, "a check must measure something"
    failed = [r for r in results if not r.passed]
    assert not failed, "\n".join(
        f"{r.name}: measured {r.measured:.6g}, expected {r.expected:.6g} (paper {r.paper:.6g}), "
        f"{r.tolerance_kind} tolerance {r.tolerance:g}" for r in failed)


def test_default_realisation_matches_paper_en(material, checks_config):
    """The default realisation's head-on en is the paper's 0.043 within the collision tolerance."""
    variant = params.load_variant()
    (en, _), _ = pair_checks.collide_in_yade(material, variant, checks_config, tangential=False)
    assert abs(en - 0.0432) / 0.0432 <= checks_config["collision"]["en_tolerance"], en


def test_a_weaker_bond_is_measured_weaker(material, checks_config):
    """The tension check measures, not repeats, Fn0: halving Fn0 halves the breaking force."""
    import dataclasses
    weak = dataclasses.replace(material, Fn0=material.Fn0 / 2)
    (result,) = pair_checks.check_tension(weak, params.load_variant(), checks_config)
    assert result.passed and abs(result.measured - material.Fn0 / 2) <= 0.005 * material.Fn0 / 2
