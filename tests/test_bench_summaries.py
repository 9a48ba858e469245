"""The benchmarks' summaries on hand-made blocks with known answers: the fastest LAMMPS skin and our
loops against it (bench-throughput), the threads' speed-up, efficiency and reproducibility
(bench-threads), and the impact study's threshold speed."""
import pytest

from postproc.studies.impact import crossover_speed, threshold
from yade_scripts.lib.bench import threads, throughput

pytestmark = [pytest.mark.yade]

DISKS = 1000


def block(loop, round_, seconds, **extra):
    return dict({"loop": loop, "round": round_, "steps": 100, "cpu_s": seconds, "wall_s": seconds}, **extra)


def test_the_fastest_lammps_skin_is_named_and_our_loops_are_set_against_it_in_round():
    blocks = []
    for r, scale in enumerate((1.0, 1.2)):  # the second round is 1.2x slower for every loop alike
        blocks += [block("run_loop", r, 2.0 * scale), block("default_run", r, 2.0 * scale),
                   block("run_loop_process", r, 2.0 * scale), block("lammps", r, 1.6 * scale, skin=0.1),
                   block("lammps_skin0.3", r, 1.0 * scale, skin=0.3), block("lammps_skin0.5", r, 1.25 * scale, skin=0.5)]
    out = throughput.summarise(blocks, DISKS)
    assert out["lammps_best_loop"] == "lammps_skin0.3" and out["lammps_best_skin"] == 0.3
    assert out["ratios"]["run_loop_over_lammps_best"] == pytest.approx(0.5)
    assert out["ratios"]["default_run_over_lammps_best"] == pytest.approx(0.5)
    assert out["ratios"]["run_loop_over_lammps"] == pytest.approx(0.8)
    assert out["ratios"]["default_run_over_run_loop_process"] == pytest.approx(1.0)


def test_threads_speedup_efficiency_and_reproducibility():
    records = []
    for r in range(3):
        records += [{"preset": "lite", "round": r, "threads": 1, "disks": DISKS, "steps": 100, "wall_s": 10.0,
                     "cpu_s": 10.0, "timeseries_sha256": "one"},
                    {"preset": "lite", "round": r, "threads": 2, "disks": DISKS, "steps": 100, "wall_s": 6.25,
                     "cpu_s": 12.0, "timeseries_sha256": f"two{r}"}]
    rows = threads.summarise(records)["lite"]["threads"]
    assert rows["1"]["speedup"] == 1.0 and rows["1"]["repeats_itself"] and rows["1"]["repeats_one_thread"]
    assert rows["2"]["speedup"] == pytest.approx(1.6) and rows["2"]["efficiency"] == pytest.approx(0.8)
    assert not rows["2"]["repeats_itself"] and not rows["2"]["repeats_one_thread"]


def test_the_impact_threshold_brackets_the_speed_where_bonds_start_to_break():
    def row(speed, broken, floor=2):
        return {"speed": speed, "bonds_broken": broken + floor, "floor": floor}
    rows = [row(0.001, 0), row(0.001, 0), row(0.002, 0), row(0.002, 0), row(0.004, 0), row(0.004, 5),
            row(0.008, 3), row(0.008, 40), row(0.016, 0)]
    # 0.004 is quiet for one case only, and the quiet 0.016 above a breaking speed does not count
    assert threshold(rows) == (0.002, 0.008)
    assert crossover_speed(0.002, 0.008) == pytest.approx(0.004)
    assert crossover_speed(None, 0.008) is None
