"""Verify the contact law pair by pair: yade -n -x yade_scripts/verify_contact.py [VARIANT ...]

Runs every check of yade_scripts/pair_checks.py for each named variant (all
variants of materials/variants.toml by default), prints a table and writes
results/contact_law.json. Exits 1 if any check fails.
"""
import json
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from materials import params  # noqa: E402
from postproc import paths  # noqa: E402
from postproc.files import write_text_atomic  # noqa: E402
from yade_scripts.lib import pair_checks  # noqa: E402


def run_checks(variant_names):
    material = params.load_material()
    variants = [params.load_variant(name) for name in variant_names]
    checks_config = params.read_toml(paths.CONTACT_CHECKS)
    rows = []
    for variant in variants:
        for check in pair_checks.ALL_CHECKS.values():
            for result in check(material, variant, checks_config):
                rows.append({"variant": variant.name, **result.as_dict()})
    return rows


def print_table(rows):
    print(f"{'variant':16s} {'check':58s} {'measured':>11s} {'expected':>11s} {'paper':>11s} {'tol':>8s}  pass")
    for row in rows:
        tol = f"{row['tolerance']:.1e}" + ("" if row["tolerance_kind"] == "relative" else "a")
        print(f"{row['variant']:16s} {row['name']:58s} {row['measured']:11.5g} {row['expected']:11.5g} "
              f"{row['paper']:11.5g} {tol:>8s}  {'PASS' if row['passed'] else 'FAIL'}")
    failed = [row for row in rows if not row["passed"]]
    print(f"{len(rows) - len(failed)} of {len(rows)} checks pass (tolerance 'a' = absolute, else relative)")
    return failed


def main():
    names = sys.argv[1:] or params.variant_names(pair_checked=True)
    try:
        rows = run_checks(names)
    except params.ParameterError as error:
        print(f"verify_contact: {error}", file=sys.stderr)
        sys.exit(2)
    paths.RESULTS.mkdir(exist_ok=True)
    write_text_atomic(paths.CONTACT_LAW_RESULTS, json.dumps(rows, indent=1))
    failed = print_table(rows)
    print(f"wrote {paths.CONTACT_LAW_RESULTS.relative_to(paths.ROOT)}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
