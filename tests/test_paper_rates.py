"""Which scene the paper-rate figures draw at each rate (postproc.studies.paper_rates.choose): the
largest scene whose runs reach gamma 5, else the one that reaches furthest. Synthetic run folders
of the demo, lite and paper presets (their disk counts are the presets', from materials/scenes.toml)."""
import os
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

from postproc.runs import open_study  # noqa: E402
from postproc.studies import paper_rates  # noqa: E402
from postproc.synthetic_study import write_synthetic_study  # noqa: E402

SMALL = dict(seeds=(0, 1), n_disks=200, n_clusters=4, snapshot_strains=(0.0, 5.0), stress_noise=0.0)


def cells_of(tmp_path, specs):
    """{(preset, model, log_rate): {dt: {name: (run, source)}}} as onset_rate.collect gives it."""
    cells = {}
    for i, (preset, log_rate, gamma_max, dt) in enumerate(specs):
        folder = tmp_path / f"s{i}"
        write_synthetic_study(folder, log_rates=(log_rate,), preset=preset, gamma_max=gamma_max, dt=dt,
                              n_rows=int(gamma_max * 20) + 1, **SMALL)
        for run in open_study(folder).used:
            cells.setdefault((preset, "frictvisco", log_rate), {}).setdefault(dt, {})[run.name] = (run, folder.name)
    return cells


def test_the_largest_scene_that_reaches_the_strain_is_drawn(tmp_path):
    cells = cells_of(tmp_path, [("paper", -3.5, 2.0, 0.2), ("lite", -3.5, 5.0, 0.1), ("demo", -3.5, 5.0, 0.1),
                                ("lite", -4.5, 1.0, 0.2), ("lite", -4.5, 1.0, 0.1), ("demo", -4.5, 1.0, 0.05),
                                ("paper", -2.5, 5.0, 0.05), ("lite", -2.5, 5.0, 0.05)])
    preset, runs = paper_rates.choose(cells, "frictvisco", -3.5)
    assert preset == "lite"                       # the paper scene stops at gamma 2
    assert {float(r.config["dt"]) for r, _ in runs} == {0.1}
    preset, runs = paper_rates.choose(cells, "frictvisco", -4.5)
    # none reaches 5: the furthest, the larger scene on a tie, its smaller dt on a tie
    assert preset == "lite" and {float(r.config["dt"]) for r, _ in runs} == {0.1}
    assert paper_rates.choose(cells, "frictvisco", -2.5)[0] == "paper"
    assert paper_rates.choose(cells, "bond_dashpots", -2.5) is None


def test_the_committed_report_is_what_the_archives_give(tmp_path):
    """make redraw-paper-rates leaves git status empty: the same text from the same archives."""
    from postproc.base import paths
    output = tmp_path / "reports" / "paper_rates.md"
    assert paper_rates.main(["--figures", str(tmp_path / "figures" / "paper_rates"), "--output", str(output)]) == 0
    # the report links the figures relative to itself: the same text wherever the two folders sit together
    assert output.read_text() == paths.report_file("paper_rates").read_text()
