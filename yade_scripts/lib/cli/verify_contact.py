"""Pair-level verification of the contact law for a list of variants (make verify-contact).

A stock variant gets every check of pair_checks.py; a variant with the dashpot
engine gets those of dashpot_pair_checks.py (its pairs are damped by the engine,
which the stock checks do not build).
"""
import json
import sys

from materials import params
from postproc.base import paths
from postproc.base.files import write_text_atomic
from yade_scripts.lib.checks import dashpot_pair_checks, pair_checks


def default_variants():
    """Every variant the checks apply to: the stock ones marked pair_checks, and the dashpot ones."""
    dashpot = [name for name in params.variant_names() if params.load_variant(name).has_dashpot_engine]
    return params.variant_names(pair_checked=True) + dashpot


def run_checks(variant_names):
    material = params.load_material()
    variants = [params.load_variant(name) for name in variant_names]
    checks_config = params.read_toml(paths.CONTACT_CHECKS)
    rows = []
    for variant in variants:
        if variant.uses_compiled_laws:
            raise params.ParameterError(f"variant {variant.name!r}: the compiled dashpot laws are checked by "
                                        "tests/test_plugin.py (against the stock laws and the Python engine), "
                                        "not by these pair checks")
        if variant.has_dashpot_engine:
            results = dashpot_pair_checks.run_all(material, variant)
        else:
            results = [r for check in pair_checks.ALL_CHECKS.values() for r in check(material, variant, checks_config)]
        rows += [{"variant": variant.name, **result.as_dict()} for result in results]
    return rows


def print_table(rows):
    print(f"{'variant':20s} {'check':58s} {'measured':>11s} {'expected':>11s} {'paper':>11s} {'tol':>8s}  pass")
    for row in rows:
        tol = f"{row['tolerance']:.1e}" + ("" if row["tolerance_kind"] == "relative" else "a")
        print(f"{row['variant']:20s} {row['name']:58s} {row['measured']:11.5g} {row['expected']:11.5g} "
              f"{row['paper']:11.5g} {tol:>8s}  {'PASS' if row['passed'] else 'FAIL'}")
    failed = [row for row in rows if not row["passed"]]
    print(f"{len(rows) - len(failed)} of {len(rows)} checks pass (tolerance 'a' = absolute, else relative)")
    return failed


def main(names):
    """Exit code: 0 all pass, 1 a check failed, 2 bad input."""
    try:
        rows = run_checks(names or default_variants())
    except params.ParameterError as error:
        print(f"verify_contact: {error}", file=sys.stderr)
        return 2
    paths.RESULTS.mkdir(exist_ok=True)
    write_text_atomic(paths.CONTACT_LAW_RESULTS, json.dumps(rows, indent=1))
    failed = print_table(rows)
    print(f"wrote {paths.CONTACT_LAW_RESULTS.relative_to(paths.ROOT)}")
    return 1 if failed else 0
