"""What the figure scripts share: the command line, the output folder, captions and saving.

A figure script only draws: its numbers come from postproc.estimates (run
folders) or from a study's json (postproc/studies/), its words from
postproc.text.
"""
import argparse
import textwrap
import time

from postproc import plotting
# the figures' command line and the studies' json, shared with the study commands
from postproc.cli import DEFAULT_STUDY, figures_dir, parser, read_result, start  # noqa: F401



def add_caption(fig, text, width_chars=None):
    """The caption as a small wrapped title above the panels."""
    width_chars = width_chars or int(fig.get_figwidth() * 16)
    fig.suptitle(textwrap.fill(text, width_chars), fontsize=7)


def save(fig, study_dir, stem, override=None):
    """Write figures/<study>/<stem>.png and .pdf; return the paths."""
    return plotting.save(fig, figures_dir(study_dir, override) / stem)


class Timer:
    """Wall-clock seconds of a block: with Timer() as t: ...; t.seconds."""

    def __enter__(self):
        self._start = time.perf_counter()
        return self

    def __exit__(self, *exc):
        self.seconds = time.perf_counter() - self._start
        return False


def json_figure_main(argv, description, name, result_file, study_module, draw):
    """The command of a figure drawn from a cross-study's json: --figures, read, draw, say what it wrote."""
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--figures", default=None, help=f"the json's folder and the output (default figures/{name})")
    args = p.parse_args(argv)
    figures = figures_dir(name, args.figures)
    written = draw(read_result(result_file(figures), study_module, ""), figures)
    for path in written:
        print(f"wrote {path}")
    return written
