"""The throughput benchmark's timed blocks (make bench-throughput) step the physics of a run.

Each block is a run of exactly its steps. The run loop with its rows and the run loop after a sync
reload must end with the same intact bonds: the lattice scene from the affine start breaks bonds
within its first steps, so a block that skipped steps or reloaded a different scene ends with a
different count. The bare engine loop leaves out the run's broken-bond checks (which erase a bond
broken in shear instead of letting it slide on the bond's slope), so its count is its own; it must
still break bonds. Timings are not asserted here (they belong to the benchmark's own files).
"""
import pytest

from yade_scripts.lib.bench import throughput

pytestmark = [pytest.mark.yade]

STEPS = 400
# fast enough that the affine start breaks bonds within STEPS at the default time step
RATE = 0.01


@pytest.fixture(scope="module")
def blocks(lattice_scene):
    keys = dict(throughput.STOCK, start="affine")
    return {name: throughput.yade_block(function, lattice_scene, STEPS, RATE, **keys)
            for name, function in (("bare", throughput.bare_block), ("run_loop", throughput.run_loop_block),
                                   ("reloaded", throughput.reloaded_block))}


def test_every_block_runs_its_steps_and_the_run_loop_writes_rows(blocks):
    assert all(block["steps"] == STEPS for block in blocks.values()), blocks
    assert blocks["run_loop"]["rows"] > 0 and blocks["run_loop"]["seconds_in_rows"] > 0.0


def test_the_run_loops_end_with_the_same_bonds(blocks, lattice_scene):
    from yade_scripts.lib.scene import scene_builder
    start = len(scene_builder.load_scene(lattice_scene).bonds)
    counts = {name: block["intact_bonds"] for name, block in blocks.items()}
    assert max(counts.values()) < start, f"a block broke no bond in {STEPS} steps ({start} bonds): {counts}"
    assert counts["run_loop"] == counts["reloaded"], counts
