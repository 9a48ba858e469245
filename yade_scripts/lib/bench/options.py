"""What the per-preset benchmarks share (YADE-free): their command line (presets and rounds) and the
YADE processes of their own that they time blocks in, each answering one JSON line."""
import argparse
import json
import subprocess

from materials import params
from postproc.base import paths


def preset_parser(prog, description, default_presets, rounds):
    """An ArgumentParser with the presets (positional) and --rounds."""
    parser = argparse.ArgumentParser(prog=prog, description=description)
    parser.add_argument("presets", nargs="*", default=list(default_presets))
    parser.add_argument("--rounds", type=int, default=rounds)
    return parser


def child_answer(yade_args, env, marker, failure, expect=None):
    """Run `yade -n <yade_args>` from the repository root and return the JSON of its last stdout line
    that starts with `marker` and a space; RuntimeError(failure + its stderr) when it fails or says none,
    and when the answer's values of `expect`'s keys are not the ones asked for."""
    done = subprocess.run(["yade", "-n", *yade_args], env=env, cwd=paths.ROOT, capture_output=True, text=True)
    lines = [line for line in done.stdout.splitlines() if line.startswith(marker + " ")]
    if done.returncode != 0 or not lines:
        raise RuntimeError(f"{failure}:\n{done.stderr[-2000:]}")
    answer = json.loads(lines[-1].split(" ", 1)[1])
    for key, asked in (expect or {}).items():
        if answer[key] != asked:
            raise RuntimeError(f"{failure}: asked for {key} {asked}, the process ran {answer[key]}")
    return answer


def unknown_presets(presets):
    """The presets that materials/scenes.toml does not define."""
    return [p for p in presets if p not in params.read_toml(paths.SCENE_PRESETS)]
