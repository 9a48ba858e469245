"""The onset against the rate (postproc/studies/onset_rate.py): which runs it takes, how it reads a
cell no run reached, and that the committed report is what the committed archives give."""
import pytest

from postproc.base import paths
from postproc.studies import onset_rate


def test_only_the_two_models_count_a_compiled_twin_as_its_python_one():
    assert [onset_rate.model_of(v) for v in ("frictvisco", "bond_dashpots_compiled", "bond_dashpots",
                                             "paper_dashpots", "frictvisco_check1")] \
        == ["frictvisco", "bond_dashpots", "bond_dashpots", None, None]


def test_a_cell_no_run_reached_is_a_lower_bound_and_a_wrong_dt_is_marked():
    assert onset_rate.cell_text({"mean": 1.0, "se": 0.0, "runs": 2, "censored": 2}) == "> 1 (2 runs, none reached it)"
    assert onset_rate.cell_text({"mean": 0.2, "se": 0.01, "runs": 5, "censored": 1}, wrong=True) == \
        "0.2 +- 0.01 (5 runs, 1 not reached: a lower bound) (dt!)"


@pytest.mark.slow
def test_a_cell_crossed_by_the_first_record_is_an_upper_bound_or_left_censored():
    """A run whose reading is at its first record (0.01) crossed somewhere before it: a cell where some
    runs did is an upper bound; one where every run did says '<= the first record', not '0.01 +- 0'."""
    every = {"mean": 0.01, "se": 0.0, "runs": 5, "censored": 0, "first_row": 5, "first_strain": 0.01}
    some = dict(every, mean=0.012, se=0.002, first_row=4)
    assert onset_rate.cell_text(every) == "<= 0.01 (5 runs, every one by its first record)"
    assert onset_rate.cell_text(some) == "0.012 +- 0.002 (5 runs, 4 by their first record: an upper bound)"


def test_the_committed_report_is_what_the_archives_give(tmp_path):
    """make redraw-onset-rate leaves git status empty: the same text from the same archives."""
    output = tmp_path / "reports" / "onset_rate.md"
    assert onset_rate.main(["--figures", str(tmp_path / "figures" / "onset_rate"), "--output", str(output)]) == 0
    assert output.read_text() == paths.report_file("onset_rate").read_text()
