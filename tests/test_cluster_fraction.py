"""The first cluster touches (postproc.first_contact) on geometry with an exact answer, and the
cluster-fraction study's slope verdict (postproc.studies.cluster_fraction)."""
import json
import math
import os
import tempfile

os.environ.setdefault("MPLCONFIGDIR", tempfile.mkdtemp(prefix="mpl-"))

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from postproc import first_contact  # noqa: E402
from postproc.studies import cluster_fraction  # noqa: E402
from postproc.synthetic_study import write_synthetic_study  # noqa: E402

L = 20.0
# two one-disk clusters of radius 0.5, B 0.6 below A and 0.86 ahead along x: under x += gamma y their
# x offset closes as 0.86 - 0.6 gamma, and they touch when it is sqrt(1 - 0.6^2) = 0.8, at gamma 0.1
TOUCH = (0.86 - 0.8) / 0.6


def test_two_disks_touch_where_the_shear_closes_their_gap():
    positions = np.array([[5.0, 5.0], [5.86, 4.4]])
    first = first_contact.first_touch(positions, [0.5, 0.5], [0, 1], L, gamma_max=0.5)
    assert first == {0: pytest.approx(TOUCH, abs=1.5 * first_contact.STRAIN_STEP), 1: first[0]}
    assert first[0] >= TOUCH - 1e-9                 # the first grid strain at or past the touch (within one step)


def test_a_touch_across_the_sheared_boundary_is_the_same_touch():
    """B at the top of the cell, 0.6 below A's image across y = 0: the Lees-Edwards image carries
    the same closing speed, so the touch comes at the same strain."""
    positions = np.array([[5.0, 0.2], [5.86, L - 0.4]])
    first = first_contact.first_touch(positions, [0.5, 0.5], [0, 1], L, gamma_max=0.5)
    assert first[0] == pytest.approx(TOUCH, abs=1.5 * first_contact.STRAIN_STEP)


def test_disks_moving_apart_never_touch_and_a_cluster_turns_as_a_rigid_body():
    positions = np.array([[5.0, 5.0], [4.14, 4.4]])          # B behind A: the shear opens the gap
    assert first_contact.first_touch(positions, [0.5, 0.5], [0, 1], L, gamma_max=0.5) == {0: math.inf, 1: math.inf}
    # a two-disk cluster turned by -gamma/2: its disks keep their distance and circle its centre
    clusters = first_contact.rigid_clusters(np.array([[4.0, 5.0], [6.0, 5.0]]), [0.5, 0.5], [0, 0], L)
    p = first_contact.positions_at(clusters, 0.4)
    assert np.hypot(*(p[1] - p[0])) == pytest.approx(2.0, rel=1e-12)
    assert math.atan2(*(p[1] - p[0])[::-1]) == pytest.approx(-0.2, rel=1e-12)
    assert p.mean(axis=0) == pytest.approx([5.0 + 0.4 * 5.0, 5.0], rel=1e-12)


def test_the_slope_verdict_tells_following_from_not_moving():
    x = np.linspace(0.02, 0.12, 12)
    wobble = np.random.default_rng(3).normal(0, 0.005, x.size)
    follows = cluster_fraction.slope(x, 0.05 + x + wobble)
    still = cluster_fraction.slope(x, 0.08 + wobble)
    assert follows["value"] == pytest.approx(1.0, abs=0.1) and cluster_fraction.verdict(follows) == \
        cluster_fraction.TOUCH_VERDICT[0]
    assert abs(still["value"]) < 0.1 and cluster_fraction.verdict(still) == cluster_fraction.TOUCH_VERDICT[1]
    assert cluster_fraction.verdict(cluster_fraction.slope([0.1, 0.2], [0.3, 0.5])) == cluster_fraction.TOUCH_VERDICT[2]


def test_the_study_reads_each_runs_fraction_and_scene(tmp_path):
    """A synthetic study given two cluster fractions: one row per rate and fraction, the runs' touches
    read from their gamma-0 snapshots (one computation per scene), the report written."""
    folder = tmp_path / "cluster_fraction"
    write_synthetic_study(folder, log_rates=(-3.0,), seeds=(0, 1, 2, 3), n_disks=60, n_clusters=3, n_rows=101,
                          gamma_max=1.0, snapshot_strains=(0.0, 1.0), stress_noise=0.0)
    for run in folder.iterdir():
        info = json.loads((run / "run.json").read_text())
        info["physics"] = {"scene": {"spec": {"cluster_fraction": 0.8 if info["seed"] < 2 else 0.7}}}
        (run / "run.json").write_text(json.dumps(info))
    output = tmp_path / "report.md"
    assert cluster_fraction.main([str(folder), "--figures", str(tmp_path / "fig"), "--output", str(output)]) == 0
    data = json.loads((tmp_path / "fig" / "cluster_fraction.json").read_text())
    assert [(c["fraction"], c["runs"]) for c in data["cells"]] == [(0.8, 2), (0.7, 2)]
    assert all(0 <= r["touch_median"] <= cluster_fraction.TOUCH_HORIZON for r in data["runs"])
    assert "does the onset follow" in output.read_text().lower()


def test_the_command_reads_scene_files_and_names_what_is_wrong(tmp_path, capsys):
    scene = tmp_path / "two.npz"
    np.savez(scene, positions=np.array([[5.0, 5.0], [5.86, 4.4]]), radii=np.array([0.5, 0.5]),
             cluster_id=np.array([0, 1]), L=L)
    assert first_contact.main([str(scene)]) == 0
    out = capsys.readouterr().out
    assert "2 clusters, half touched another by gamma 0.1" in out and "share touched by gamma 0.01: 0.00" in out
    assert first_contact.main([]) == 2
