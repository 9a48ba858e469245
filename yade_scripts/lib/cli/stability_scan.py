"""stability_scan: the library side of yade_scripts/stability_scan.py (see its docstring)."""
import json
import sys
import time

import yade

from materials import params
from postproc.base import paths
from yade_scripts.lib.checks import stability
from yade_scripts.lib.run import run_config
from yade_scripts.lib.run.provenance import project_commit
from yade_scripts.lib.scene import hand_built_scenes, scene_builder

LATTICE_SCENE = paths.SCENES / "stability_lattice.npz"


def lattice_scene(material, lattice):
    """Triangular-lattice clusters, built by the tests' hand-built scene generator."""
    hand_built_scenes.lattice_cluster_scene(LATTICE_SCENE, material, lattice["clusters_per_side"],
                                           lattice["cluster_radius"], lattice["spacing"])
    return LATTICE_SCENE


def demo_scene(sc):
    return scene_builder.ensure_scene(sc["demo_preset"], sc["demo_seed"])


def write_json(path, data):
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=1))
    tmp.replace(path)


def timed(label, function, *args):
    start = time.perf_counter()
    result = function(*args)
    seconds = time.perf_counter() - start
    print(f"stability_scan: {label}: {seconds:.1f} s", file=sys.stderr, flush=True)
    return result, seconds


def print_pair_table(rows):
    print(f"{'dt':>7s} {'en':>8s} {'en err':>8s} {'et':>8s} {'et err':>8s} {'F tension':>10s} {'err':>8s} "
          f"{'F shear':>10s} {'err':>8s} {'wall s/t0':>10s}")
    for r in rows:
        print(f"{r['dt']:7.4g} {r['en']:8.4f} {r['en_relative_error']:+8.3f} {r['et']:8.4f} "
              f"{r['et_absolute_error']:+8.4f} {r['tension_breaking_force']:10.5g} {r['tension_relative_error']:+8.4f} "
              f"{r['shear_breaking_force']:10.5g} {r['shear_relative_error']:+8.4f} {r['wall_s_per_t0']:10.3g}")
    print("en error relative to the variant's own model at the reference step, et error absolute; "
          "breaking forces against Fn0, Ft0 (kinematic loading)")


def print_case_table(cases):
    print(f"{'case':34s} {'measured dt_c':>14s} {'bracket':>19s} {'theory':>8s} {'diff':>8s}   past the limit (x factor)")
    for case in cases:
        past = case["past_limit"]
        if case["case"] == "binary_collision":
            seen = f"en {past['en']:.3f}, energy x{past['energy_ratio']:.3g}"
        elif case["case"].startswith("bonded_pair"):
            seen = (f"energy x{past['energy_growth']:.3g}, bond broke at step {past['bond_broke_at_step']}, "
                    f"{'pair lost (apart)' if past['separated'] else 'still together'}")
        else:
            seen = (f"{100 * past['bonds_broken_fraction']:.0f} % bonds broken, "
                    f"{'stopped: ' + past['message'] if past['failed'] else 'run finished'}")
        label = case.get("label", case["case"])
        bracket = f"[{case['bracket'][0]:.4f}, {case['bracket'][1]:.4f}]"
        print(f"{label:34s} {case['measured_critical_dt']:14.4f} {bracket:>19s} {case['theory_critical_dt']:8.4f} "
              f"{100 * case['relative_difference']:+7.2f}%   {seen}")
        for extreme in case.get("phase_extremes", []):
            print(f"{'  contact phase ' + format(extreme['contact_phase'], 'g'):34s} "
                  f"{extreme['measured_critical_dt']:14.4f} {'':>19s} {extreme['theory_critical_dt']:8.4f} "
                  f"{100 * (extreme['measured_critical_dt'] / extreme['theory_critical_dt'] - 1):+7.2f}%")
        if "run_error" in case:
            error = case["run_error"]
            past = error["past_limit"]
            print(f"{'  shear run stops (RunError) from':34s} {error['measured_dt']:14.4f} "
                  f"{'[{:.4f}, {:.4f}]'.format(*error['bracket']):>19s} {'':8s} {'':8s}   "
                  f"x factor: {past['message']}")


def main(argv):
    names = argv
    name = names[0] if names else None  # None: the default variant, written to results/ itself
    if len(names) > 1:
        print("usage: yade -n -x yade_scripts/stability_scan.py [VARIANT]", file=sys.stderr)
        sys.exit(2)
    try:
        material = params.load_material()
        variant = params.load_variant(name)
        if variant.has_dashpot_engine:  # the pair cases step bare laws, without the Python engine
            raise params.ParameterError(f"variant {variant.name!r} adds its dashpots by the Python engine, which "
                                        "the pair cases do not run: scan its compiled twin (make plugin)")
        cfg = stability.load_config()
    except params.ParameterError as error:
        print(f"stability_scan: {error}", file=sys.stderr)
        sys.exit(2)
    sc = cfg["sheared_cluster"]
    stability_results, pair_results = paths.stability_results(name)
    defaults = params.read_toml(run_config.DEFAULTS_FILE)
    header = {"variant": variant.as_dict(), "material": material.as_dict(), "config": cfg,
              "yade_version": yade.config.version, "project_commit": project_commit()}
    seconds = {}

    rows, seconds["pair_time_step"] = timed("pair time-step scan", stability.pair_time_step_scan, material, variant,
                                            cfg["pair_time_step"]["dts"])
    write_json(pair_results, dict(header, rows=rows))

    cases = []
    collision, seconds["binary_collision"] = timed("binary collision", stability.critical_dt_binary_collision,
                                                   material, variant, cfg)
    cases.append(dict(collision, label="binary collision (phase 0.5)"))
    pair, seconds["bonded_pair"] = timed("bonded pair", stability.critical_dt_bonded_pair, material, variant, cfg)
    cases.append(dict(pair, label="bonded pair (tangential mode)"))
    normal, seconds["bonded_pair_normal"] = timed("bonded pair, normal mode", stability.critical_dt_bonded_pair,
                                                  material, variant, cfg, 0.0)
    cases.append(dict(normal, label="bonded pair (normal mode only)"))
    for label, scene_path in (("sheared lattice clusters", lattice_scene(material, sc["lattice"])),
                              ("sheared demo scene", demo_scene(sc))):
        cluster, seconds[label] = timed(label, stability.critical_dt_sheared_cluster, material, variant, scene_path,
                                        cfg)
        cases.append(dict(cluster, label=label))
    limits = stability.theoretical_limits(material, variant)
    refusal, one_contact, network = run_config.stability_limit(material, demo_scene(sc), defaults["stability_fraction"],
                                                             variant)
    write_json(stability_results, dict(header, theory=limits, cases=cases, wall_s=seconds,
                                       run_refusal_dt=refusal, run_default_dt=defaults["dt"]))

    print_pair_table(rows)
    print()
    print_case_table(cases)
    print(f"on the demo scene the shear run refuses dt > {refusal:.4g} t0 (stability_fraction "
          f"{defaults['stability_fraction']} x min(one contact {one_contact:.4g}, bond network {network:.4g})); "
          f"runs use dt = {defaults['dt']}")
    print(f"wrote {paths.display(stability_results)} and {paths.display(pair_results)}")
    sys.exit(0)

