"""The command line the per-preset benchmarks share: presets and rounds (YADE-free)."""
import argparse

from materials import params
from postproc import paths


def preset_parser(prog, description, default_presets, rounds):
    """An ArgumentParser with the presets (positional) and --rounds."""
    parser = argparse.ArgumentParser(prog=prog, description=description)
    parser.add_argument("presets", nargs="*", default=list(default_presets))
    parser.add_argument("--rounds", type=int, default=rounds)
    return parser


def unknown_presets(presets):
    """The presets that materials/scenes.toml does not define."""
    return [p for p in presets if p not in params.read_toml(paths.SCENE_PRESETS)]
