"""The committed impact report is what its committed archive gives (make redraw-impact), and its
threshold and crossover are the archive's (no YADE)."""
import os
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

from postproc.studies import impact  # noqa: E402


def test_the_committed_report_redraws_from_its_archive_unchanged():
    assert impact.build(impact.ARCHIVE) == impact.REPORT.read_text()


def test_the_threshold_is_bracketed_by_a_quiet_and_a_breaking_speed_in_the_archive():
    import json
    rows = json.loads((impact.ARCHIVE / "impact.json").read_text())["rows"]
    for model in {r["model"] for r in rows}:
        mine = [r for r in rows if r["model"] == model]
        below, breaking = impact.threshold(mine)
        assert below < breaking
        assert all(r["bonds_broken"] <= r["floor"] for r in mine if 0 < r["speed"] <= below)
        assert all(r["bonds_broken"] > r["floor"] for r in mine if r["speed"] >= breaking)
