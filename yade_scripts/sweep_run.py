"""Run one line of a sweep table: yade -n -x yade_scripts/sweep_run.py TABLE LINE

LINE is the line number in the table file (as yade-batch counts). Under
yade-batch (`yade-batch TABLE yade_scripts/sweep_run.py`) both come from the
YADE_BATCH variable instead. Writes the run's input file to
runs/<study>/configs/, builds the scene if it is missing, shears (resuming
if a checkpoint exists) and marks the run folder done. Exit codes as shear.py.
"""
import json
import os
import re
import sys
from pathlib import Path

# yade -x runs this file in its own namespace, where __file__ is /usr/bin/yade
sys.path.insert(0, str(Path(sys.argv[0]).resolve().parent.parent))

from materials import params  # noqa: E402
from postproc import paths, sweep_table  # noqa: E402
from postproc.files import write_text_atomic  # noqa: E402
from yade_scripts import run_config  # noqa: E402


def table_and_line(argv):
    if len(argv) == 2:
        return argv[0], int(argv[1])
    # yade-batch sets YADE_BATCH to TABLE:LINE wrapped in an HTML link: <a href="jobs/N/table">TABLE:LINE</a>
    batch = re.sub(r"<[^>]*>", "", os.environ.get("YADE_BATCH", ""))
    if ":" in batch:
        table, line = batch.rsplit(":", 1)
        return table, int(line)
    raise sweep_table.TableError("usage: sweep_run.py TABLE LINE (or run under yade-batch)")


def write_config(line):
    line.config_file.parent.mkdir(parents=True, exist_ok=True)
    text = "".join(f"{key} = {json.dumps(value)}\n" for key, value in line.run_config().items())
    return write_text_atomic(line.config_file, f"# {line.table}:{line.lineno}\n" + text)


def ensure_scene(preset, seed):
    """The scene file of (preset, seed), built first if it is missing."""
    path = paths.scene_file(preset, seed)
    if path.exists():
        return path
    from yade_scripts import scene_builder
    spec = scene_builder.load_spec(preset, seed)
    scene = scene_builder.build_preset_scene(spec, progress=lambda m: print(m, file=sys.stderr, flush=True))
    scene_builder.save_scene(scene, path)
    return path


def main():
    try:
        table, lineno = table_and_line(sys.argv[1:])
        line = sweep_table.line_by_number(table, lineno)
        ensure_scene(line.preset, line.seed)
        config = run_config.load_run_config(write_config(line))
    except (sweep_table.TableError, params.ParameterError, RuntimeError, ValueError) as error:
        print(f"sweep_run: {error}", file=sys.stderr)
        sys.exit(2)
    from yade_scripts import shear_run
    shear_run.execute_or_exit(shear_run.prepare(config, "sweep_run"), "sweep_run")
    line.done_stamp.touch()
    sys.exit(0)


if __name__ == "__main__":
    main()
