"""The optional compiled dashpot laws (yade_scripts/plugin/, make plugin YADE_SRC=...).

Skipped, saying why, when the plugin is not built or not loaded (a fresh clone: nothing here is
needed). With it (make test sets YADE_PREFIX when build/plugin/ exists):
(a) dashpots at zero: the compiled laws are byte-identical to the stock ones, every step, on a
    bonded pair broken in shear and one broken in tension, and on a small hand-built scene of four
    lattice clusters that touch and break for 300 steps; a stock run is byte-identical with and
    without YADE_PREFIX (the plugin's prefix loaded);
(b) the Python engine (dashpots.py) against the compiled laws, same scene and start, both breakage
    criteria: positions within round-off over 300 steps at dt 0.04 (the lattice's limit with the
    dashpots). Measured here: max |dx| 7.1e-15 / 1.1e-14 d (cell L = 22 d: a few ulps), dissipation
    3.3e-15 / 5.4e-14 relative, the same bonds broken; tolerance 1e-12 d and 1e-12.
(c) SceneCompactor: after a load it moves every body, state, shape, bound, interaction, geometry
    and physics to fresh consecutive memory with unchanged values, and a run that compacts after
    every reload has the timeseries of one that does not, byte for byte (a round-off change shows:
    sorted and unsorted reloads differ in bytes, tests/test_speed_changes.py).
(d) ShearFrameSortTrigger: on a small scene whose clusters collide and break, it re-sorts less
    than YADE's own trigger and the scene has the same contacts at every step; run_defaults'
    sort_trigger 'auto' is it exactly where it is loaded.
The refusals of a compiled variant and of sort_trigger = 'unsheared' without the plugin (exit 2,
one line), and of going on without it with a folder that used the trigger (a finished one is
left alone), run in every case.
"""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from yade import Omega
from yade.minieigenHP import Vector3

from materials import params
from postproc.base import paths
from yade_scripts.lib.bench import benchmarks
from yade_scripts.lib.checks.pair_checks import KINEMATIC, PairScene
from yade_scripts.lib.law import contact_law, dashpots
from yade_scripts.lib.run import shear_run, shear_state
from yade_scripts.lib.run.cell import cell_area
from yade_scripts.lib.run.shear_run import ShearRun, resolved
from yade_scripts.lib.scene import hand_built_scenes

import makefile_vars  # tests/
from shear_processes import SHEAR, run_yade, shear_lines, yade_run

pytestmark = [pytest.mark.yade]

O = Omega()
ROOT = Path(__file__).resolve().parent.parent
WHY = contact_law.why_compiled_laws_missing()
needs_plugin = pytest.mark.skipif(WHY is not None, reason=WHY or "")

STEPS = 300
# clusters 11 d apart: their edge disks touch, so contacts (FrictViscoPhys) form, slide and get capped,
# and bonds break in shear and tension from the first steps; a row of clusters across y = 0
LATTICE = dict(clusters_per_side=2, cluster_radius=6.0, spacing=11.0, y_shift=5.5)
POSITION_TOLERANCE = 1e-12   # in d; measured 7.1e-15
# the bond dashpots bring the lattice network's critical step to 0.082 t0: runs accept dt <= 0.041
LATTICE_DT = 0.04
DISSIPATION_TOLERANCE = 1e-12  # relative; measured 4e-15 (spring), 3.5e-14 (total)


@pytest.fixture(autouse=True)
def _no_engine_left():
    yield
    dashpots.Dashpots.uninstall()


@pytest.fixture(scope="module")
def lattice(tmp_path_factory):
    path = tmp_path_factory.mktemp("plugin") / "lattice.npz"
    hand_built_scenes.lattice_cluster_scene(path, params.load_material(), **LATTICE)
    return path


@pytest.fixture
def zero_dashpots(monkeypatch):
    """ContactModel.engines() gives the compiled laws etaN = etaT = 0 (before the first step)."""
    original = contact_law.ContactModel.engines

    def engines(self, extra=()):
        built = original(self, extra)
        for engine in built:
            if isinstance(engine, contact_law.InteractionLoop):
                for law in engine.lawDispatcher.functors:
                    name = type(law).__name__
                    if name == contact_law.COMPILED_BOND_LAW:
                        law.etaN = law.etaT = 0.0
                    elif name == contact_law.COMPILED_CONTACT_LAW:
                        law.etaT = 0.0
        return built

    monkeypatch.setattr(contact_law.ContactModel, "engines", engines)


def _law_names():
    loop = next(e for e in O.engines if isinstance(e, contact_law.InteractionLoop))
    return sorted(type(f).__name__ for f in loop.lawDispatcher.functors)


def _state():
    """Every body's pos, vel, angVel, ori, force, torque and every real interaction's ids and phys
    forces (sorted), as bytes."""
    bodies = np.array([[*b.state.pos, *b.state.vel, *b.state.angVel, *b.state.ori, *O.forces.f(b.id),
                        *O.forces.t(b.id)] for b in O.bodies], dtype=float)
    inters = sorted([i.id1, i.id2, *i.phys.normalForce, *i.phys.shearForce,
                     float(getattr(i.phys, "cohesionBroken", -1))] for i in O.interactions.all(True))
    return bodies.tobytes() + np.array(inters, dtype=float).tobytes()


def _pair_history(variant_name, velocity, steps=400, dt=0.01):
    material = params.load_material()
    scene = PairScene(material, params.load_variant(variant_name), 0, 0, material.diameter_small, dt, bonded=True)
    O.bodies[1].state.blockedDOFs = KINEMATIC
    O.bodies[1].state.vel = Vector3(velocity[0], velocity[1], 0.0)
    history, first = [], {}
    for k in range(steps):
        scene.step()
        history.append(_state())
        inter = scene.interaction()
        kind = "none" if inter is None else ("bond" if scene.bonded() else type(inter.phys).__name__)
        first.setdefault(kind, k)
    return history, first, _law_names()


@needs_plugin
@pytest.mark.parametrize("how, velocity", [("shear", (0.5e-3, 1.0e-2)), ("tension", (1.0e-2, 2.0e-3))])
def test_zero_dashpots_are_the_stock_law_on_a_pair_through_breakage(zero_dashpots, how, velocity):
    stock, events, stock_laws = _pair_history("frictvisco", velocity)
    compiled, compiled_events, compiled_laws = _pair_history("paper_dashpots_compiled", velocity)
    assert contact_law.COMPILED_BOND_LAW in compiled_laws and contact_law.COMPILED_BOND_LAW not in stock_laws
    assert "bond" in events and "none" in events and events == compiled_events, (events, compiled_events)
    differing = [k for k, (a, b) in enumerate(zip(stock, compiled)) if a != b]
    assert not differing, f"broken in {how}: first differing step {differing[0]} of {len(stock)}"


def _built_run(scene, tmp, variant_name):
    """A shear run of the lattice scene with the variant, built (gamma 0) and not stepped."""
    tmp.mkdir()
    run = ShearRun(resolved(benchmarks.bench_config(scene, tmp, 10.0, variant=variant_name, dt=LATTICE_DT)))
    run.build()
    return run


def _scene_history(scene, tmp, variant_name, steps=STEPS):
    run = _built_run(scene, tmp, variant_name)
    history, contacts = [], 0
    for k in range(steps):
        shear_run.steps(1)
        if (k + 1) % run.check_steps == 0:
            run.registry.update_if_sheared()
        history.append(_state())
        if k % 50 == 0:
            contacts = max(contacts, sum(type(i.phys).__name__ == "FrictViscoPhys" for i in O.interactions.all(True)))
    run.registry.refresh()
    return history, (run.registry.initial_count, len(run.registry.bonds), contacts), _law_names()


@needs_plugin
def test_zero_dashpots_are_the_stock_laws_on_a_sheared_lattice_scene(zero_dashpots, lattice, tmp_path):
    stock, info, _ = _scene_history(lattice, tmp_path / "stock", "frictvisco")
    compiled, compiled_info, laws = _scene_history(lattice, tmp_path / "compiled", "paper_dashpots_compiled")
    assert laws == sorted([contact_law.COMPILED_BOND_LAW, contact_law.COMPILED_CONTACT_LAW])
    assert info == compiled_info
    initial, left, contacts = info
    assert left < initial - 100 and contacts > 50, f"the scene must break bonds and make contacts: {info}"
    differing = [k for k, (a, b) in enumerate(zip(stock, compiled)) if a != b]
    assert not differing, f"first differing step {differing[0]} of {STEPS}"


def _python_engine_run(scene, tmp, variant_name, steps=STEPS):
    run = _built_run(scene, tmp, variant_name)
    config = run.config
    positions = []
    for k in range(steps):
        O.step()
        if run.energy_check is not None:
            assert run.energy_check.step() < config.max_energy_gain
        if (k + 1) % run.check_steps == 0:
            run.registry.update_if_sheared()
        positions.append(np.array([[b.state.pos[0], b.state.pos[1]] for b in O.bodies]))
    run.registry.refresh()
    engine = run.dashpots
    pos, vel, _, mass, _ = shear_state.body_arrays()
    shares = shear_state.per_disk_stress(pos, shear_state.fluctuation_velocities(pos, vel), mass, engine)
    total, _ = shear_state.stress_tensor(engine.stress())
    result = {"positions": np.array(positions), "dissipation": engine.dissipation, "stress": engine.stress(),
              "bonds": run.registry.bonds.copy(), "power": engine.power(),
              "disk_sum": shares.sum(axis=0) / cell_area(), "total": total[[0, 1, 0], [0, 1, 1]]}
    dashpots.Dashpots.uninstall()
    return result


@needs_plugin
@pytest.mark.parametrize("python_variant", ["paper_dashpots", "bond_dashpots_total"])
def test_python_engine_matches_the_compiled_law(lattice, tmp_path, python_variant):
    """Same scene, same start; the energy check (with the dashpots' dissipation) runs in both."""
    python = _python_engine_run(lattice, tmp_path / "python", python_variant)
    compiled = _python_engine_run(lattice, tmp_path / "compiled", python_variant + "_compiled")
    np.testing.assert_array_equal(python["bonds"], compiled["bonds"])
    assert len(python["bonds"]) < 1152 - 100
    dx = np.abs(python["positions"] - compiled["positions"]).max()
    print(f"{python_variant}: max |dx| {dx:.2e} d over {STEPS} steps, dissipation {python['dissipation']:.6g} "
          f"(relative difference {abs(python['dissipation'] - compiled['dissipation']) / python['dissipation']:.1e}), "
          f"bonds {len(python['bonds'])} of 1152 left in both")
    assert dx <= POSITION_TOLERANCE, f"max |position difference| {dx:.3g} d over {STEPS} steps"
    assert python["dissipation"] > 0
    assert abs(python["dissipation"] - compiled["dissipation"]) <= DISSIPATION_TOLERANCE * python["dissipation"]
    scale = np.abs(python["stress"]).max()
    np.testing.assert_allclose(compiled["stress"], python["stress"], rtol=0, atol=1e-9 * scale)
    assert compiled["power"] == pytest.approx(python["power"], rel=1e-9)
    # the per-disk shares: the Python engine's hold its forces, the compiled laws' lack exactly their
    # virial (reports label those runs' stress consistency rows apart, postproc/report.py)
    dashpot_part = compiled["stress"][[0, 1, 0], [0, 1, 1]]
    scale = np.abs(python["total"]).max()
    assert np.abs(dashpot_part).max() > 1e-3 * scale, "the dashpots must carry some stress here"
    np.testing.assert_allclose(python["disk_sum"], python["total"], rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(compiled["disk_sum"] + dashpot_part, compiled["total"], rtol=0, atol=1e-9 * scale)


def _environment(with_prefix):
    env = dict(os.environ, PYTHONPATH=f"{ROOT}:/usr/lib/x86_64-linux-gnu/yade-double/py", OMP_NUM_THREADS="1")
    env.pop("YADE_PREFIX", None)
    if with_prefix:
        env["YADE_PREFIX"] = contact_law.PLUGIN_PREFIX
    return env


def test_the_law_looks_for_the_plugin_where_the_makefile_builds_it():
    # a wrong prefix here turns the compiled-law tests into skips and says 'not built' where it is
    assert [value.replace("$(ROOT)", str(paths.ROOT)) for value in makefile_vars.assigned("PLUGIN_PREFIX")] \
        == [contact_law.PLUGIN_PREFIX]


@pytest.mark.skipif(not contact_law.plugin_built(), reason="the compiled dashpot law is not built "
                    "(make plugin YADE_SRC=/path/to/yade-2023.02a)")
def test_a_stock_run_is_byte_identical_with_the_plugin_prefix(lattice, tmp_path):
    files = []
    for with_prefix in (False, True):
        out = tmp_path / f"state_{with_prefix}.npy"
        done = subprocess.run([sys.executable, str(ROOT / "tests" / "plugin_stock_state.py"), str(lattice), str(out),
                               "200"], env=_environment(with_prefix), capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        assert f"plugin loaded: {with_prefix}" in done.stdout
        files.append(out.read_bytes())
    assert files[0] == files[1]


def test_a_compiled_variant_without_the_plugin_is_refused_before_it_runs(lattice, tmp_path):
    run_file = tmp_path / "run.toml"
    run_file.write_text(f'scene = "{lattice}"\nshear_rate = 0.01\ngamma_max = 0.1\noutput = "{tmp_path / "out"}"\n'
                        f'variant = "paper_dashpots_compiled"\ndt = {LATTICE_DT}\n')
    done = run_yade(SHEAR, run_file, env=_environment(False), cwd=None)
    assert done.returncode == 2, done.stderr
    lines = shear_lines(done.stderr)
    assert len(lines) == 1, done.stderr
    assert "paper_dashpots_compiled" in lines[0] and "needs the compiled dashpot law" in lines[0]
    # not built: "make plugin YADE_SRC=..."; built (this machine) but started without the prefix: "YADE_PREFIX=..."
    assert ("make plugin" in lines[0]) if not contact_law.plugin_built() else ("YADE_PREFIX=" in lines[0])
    assert not (tmp_path / "out" / "timeseries.csv").exists()


# -- SceneCompactor: a loaded scene copied into consecutive memory --------------------------------
COMPACTOR_MISSING = contact_law.why_plugin_missing(contact_law.COMPACTOR)
needs_compactor = pytest.mark.skipif(COMPACTOR_MISSING is not None, reason=COMPACTOR_MISSING or "")
NO_COMPACTION = ROOT / "tests" / "no_compaction_shear.py"
# the 3 x 3 lattice from the affine start (tests/test_speed_changes.py's): bonds break from the
# first rows, interactions are erased and created, and a reload every 200 steps is compacted
COMPACTION_RUN = {"shear_rate": 0.01, "start": "affine", "sync_steps": 200, "gamma_max": 0.4}


def _address(obj):
    """The C++ address YADE's repr gives ("<Body instance at 0x...>")."""
    return int(repr(obj).rsplit(" at ", 1)[1].rstrip(">"), 16)


def _body_values():
    return [(tuple(b.state.pos), tuple(b.state.vel), tuple(b.state.angVel), b.state.mass, b.state.blockedDOFs,
             b.shape.radius, len(b.intrs())) for b in O.bodies]


def _interaction_values():
    return [(i.id1, i.id2, tuple(i.phys.normalForce), tuple(i.phys.shearForce), tuple(i.geom.normal),
             i.geom.penetrationDepth, i.isReal) for i in O.interactions if i.isReal]


@needs_compactor
def test_compaction_copies_the_bodies_into_consecutive_memory_with_their_values(tmp_path):
    scene = tmp_path / "lattice9.npz"
    hand_built_scenes.lattice_cluster_scene(scene, params.load_material(), 3, 6.0, 13.0)
    run = ShearRun(resolved(benchmarks.bench_config(scene, tmp_path, 0.05, rate=0.01, start="affine")))
    run.build()
    O.run(100, True)
    run.sync(checkpoint=False)  # compacts
    O.saveTmp("compaction_test")
    O.loadTmp("compaction_test")  # a loaded scene, not compacted
    loaded = [_address(b) for b in O.bodies]
    bodies, interactions = _body_values(), _interaction_values()
    copied = getattr(__import__("yade.wrapper").wrapper, contact_law.COMPACTOR).compact()
    compacted = [_address(b) for b in O.bodies]
    # every body, state, shape and bound and every interaction, geometry and physics
    assert copied == 4 * len(O.bodies) + len(O.interactions) + 2 * O.interactions.countReal()
    assert not set(loaded) & set(compacted)
    strides = np.diff(compacted)
    # loaded, bodies lie between their interactions (strides of 1-4 Body sizes); copied, one
    # after the other: one stride for all but the few where the allocator starts a new slab
    assert np.mean(strides == np.median(strides)) > 0.9 > np.mean(np.diff(loaded) == np.median(strides))
    assert repr(_body_values()) == repr(bodies)  # repr: nan (a loaded geometry's depth) equals itself
    assert repr(_interaction_values()) == repr(interactions)
    O.run(50, True)  # the copies step


@needs_compactor
def test_compacted_reloads_change_no_result(tmp_path):
    scene = tmp_path / "lattice9.npz"
    hand_built_scenes.lattice_cluster_scene(scene, params.load_material(), 3, 6.0, 13.0)
    series = []
    for entry in (SHEAR, NO_COMPACTION):
        keys = dict(COMPACTION_RUN, scene=str(scene), output=str(tmp_path / entry.stem))
        path = tmp_path / f"{entry.stem}.toml"
        path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in keys.items()))
        process = yade_run(path, entry)
        _, err = process.communicate(timeout=300)
        assert process.returncode == 0, err[-2000:]
        series.append((tmp_path / entry.stem / "timeseries.csv").read_bytes())
    rows = [s.decode().splitlines() for s in series]
    assert len(rows[0]) > 20
    bonds = [int(r.split(",")[rows[0][0].split(",").index("intact_bonds")]) for r in rows[0][1:]]
    assert bonds[-1] < bonds[0]  # bonds broke while it ran: interactions erased between reloads
    assert series[0] == series[1]


# -- ShearFrameSortTrigger: the collider's re-sort trigger in the unsheared frame ----------------
TRIGGER_MISSING = (None if contact_law.sort_trigger_loaded()
                   else contact_law.why_plugin_missing(contact_law.SORT_TRIGGER))
needs_trigger = pytest.mark.skipif(TRIGGER_MISSING is not None, reason=TRIGGER_MISSING or "")
TRIGGER_STEPS = 400
# a cell of 3 x 3 clusters (L = 39 d) at 0.01 from the affine start: a disk at the top moves 0.01 d
# per step with the flow, so YADE's trigger re-sorts every ~6 steps while the clusters collide and
# break (2592 bonds to 180); measured: 66 re-sorts with YADE's trigger, 11 with the plugin's, the same
# contacts at every step and here the same positions to the bit. On larger scenes they differ in
# round-off (demo, 600 steps: 7e-13 d; interactions made at other steps sum forces in another
# order): 1e-9 d allows that and fails on a missed or late contact (a 1e-3 d overlap in one step)
TRIGGER_POSITIONS = 1e-9


def _contacts_per_step(scene, folder, trigger):
    (folder / trigger).mkdir()
    run = ShearRun(resolved(benchmarks.bench_config(scene, folder / trigger, 0.2, rate=0.01, start="affine", dt=0.05,
                                                    sort_trigger=trigger)))
    run.build()
    collider = next(e for e in O.engines if isinstance(e, contact_law.InsertionSortCollider))
    sorts, contacts, bonds = collider.numAction, [], [len(run.registry.bonds)]
    for _ in range(TRIGGER_STEPS):
        O.step()
        contacts.append(sorted((i.id1, i.id2) for i in O.interactions if i.isReal))
    positions = np.array([tuple(b.state.pos) for b in O.bodies])
    run.registry.refresh()
    return collider.numAction - sorts, contacts, positions, bonds + [len(run.registry.bonds)]


@needs_trigger
def test_the_unsheared_trigger_sorts_less_and_finds_the_same_contacts(tmp_path):
    scene = tmp_path / "lattice9.npz"
    hand_built_scenes.lattice_cluster_scene(scene, params.load_material(), 3, 6.0, 13.0)
    stock_sorts, stock, stock_positions, stock_bonds = _contacts_per_step(scene, tmp_path, "absolute")
    sorts, contacts, positions, bonds = _contacts_per_step(scene, tmp_path, "unsheared")
    assert sorts < stock_sorts / 2, (sorts, stock_sorts)
    assert stock_bonds[1] < stock_bonds[0], "bonds must break while it runs"
    differ = [k for k in range(TRIGGER_STEPS) if contacts[k] != stock[k]]
    assert not differ, f"other contacts at steps {differ[:5]}"
    assert bonds == stock_bonds
    assert np.max(np.abs(positions - stock_positions)) <= TRIGGER_POSITIONS


def test_auto_is_the_plugins_trigger_where_it_is_loaded_else_yades(lattice, tmp_path):
    run = ShearRun(resolved(benchmarks.bench_config(lattice, tmp_path, 0.01, rate=0.01)))
    assert run.config.sort_trigger == ("unsheared" if contact_law.sort_trigger_loaded() else "absolute")
    run.build()
    names = [type(e).__name__ for e in O.engines]
    assert (contact_law.SORT_TRIGGER in names) == contact_law.sort_trigger_loaded()


def test_the_unsheared_trigger_without_the_plugin_is_refused_before_it_runs(lattice, tmp_path):
    run_file = tmp_path / "run.toml"
    run_file.write_text(f'scene = "{lattice}"\nshear_rate = 0.01\ngamma_max = 0.1\noutput = "{tmp_path / "out"}"\n'
                        'sort_trigger = "unsheared"\n')
    done = run_yade(SHEAR, run_file, env=_environment(False), cwd=None)
    assert done.returncode == 2, done.stderr
    lines = shear_lines(done.stderr)
    assert len(lines) == 1, done.stderr
    assert "sort_trigger = 'unsheared' needs the plugin's ShearFrameSortTrigger" in lines[0], lines[0]
    assert not (tmp_path / "out").exists()


def test_a_folder_that_used_the_plugins_trigger_goes_on_only_with_it(tmp_path):
    """Finished, it is left alone anywhere; asked to go further without the plugin (its checkpoint
    holds the engine), it is refused before anything runs: exit 2, one line, the folder untouched."""
    scene = tmp_path / "lattice9.npz"
    hand_built_scenes.lattice_cluster_scene(scene, params.load_material(), 3, 6.0, 13.0)

    def shear(gamma_max):
        run_file = tmp_path / "run.toml"
        run_file.write_text(f'scene = "{scene}"\nshear_rate = 0.01\ngamma_max = {gamma_max}\n'
                            f'output = "{tmp_path / "out"}"\nsort_trigger = "absolute"\n')
        return run_yade(SHEAR, run_file, env=_environment(False), cwd=None)
    done = shear(0.02)
    assert done.returncode == 0, done.stderr
    record = json.loads((tmp_path / "out" / "run.json").read_text())
    record["config"]["sort_trigger"] = "unsheared"  # as a run made where the plugin was loaded
    (tmp_path / "out" / "run.json").write_text(json.dumps(record))
    before = (tmp_path / "out" / "timeseries.csv").read_bytes()
    again = shear(0.02)
    assert again.returncode == 0 and "already finished" in again.stderr, again.stderr
    further = shear(0.04)
    assert further.returncode == 2, further.stderr
    lines = shear_lines(further.stderr)
    assert len(lines) == 1 and "sort_trigger = 'unsheared' needs the plugin's ShearFrameSortTrigger" in lines[0], \
        further.stderr
    assert (tmp_path / "out" / "timeseries.csv").read_bytes() == before
