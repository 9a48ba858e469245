"""build_scene: the library side of yade_scripts/build_scene.py (see its docstring)."""
import json
import sys

from materials import params
from postproc.base import paths
from yade_scripts.lib.scene import scene_builder

USAGE = "usage: build_scene.py PRESET SEED [n_small N_small n_large N_large]"


def parse(argv):
    if len(argv) not in (2, 6):
        raise params.ParameterError(USAGE)
    preset, seed = argv[0], argv[1]
    try:
        seed = int(seed)
        counts = [None if value == "-" else int(value) for value in argv[2:]]
    except ValueError:
        raise params.ParameterError(f"seed and counts must be integers ({USAGE})") from None
    return preset, seed, dict(zip(scene_builder.PRESET_KEYS, counts))


def main(argv):
    try:
        preset, seed, overrides = parse(argv)
        spec = scene_builder.load_spec(preset, seed, overrides)
        scene = scene_builder.build_preset_scene(spec, progress=lambda m: print(m, file=sys.stderr, flush=True))
    except (params.ParameterError, ValueError) as error:
        print(f"build_scene: {error}", file=sys.stderr)
        sys.exit(2)
    out = paths.scene_file(scene_label(spec, overrides), seed)
    scene_builder.save_scene(scene, out)
    print(json.dumps(scene_builder.scene_summary(scene), indent=1))
    print(f"wrote {out.relative_to(paths.ROOT)}")
    sys.exit(0)


def scene_label(spec, overrides):
    """The preset's name, or one that spells the counts when they were overridden."""
    if all(value is None for value in overrides.values()):
        return spec.preset
    return f"{spec.preset}-{spec.n_small}x{spec.N_small}+{spec.n_large}x{spec.N_large}"

