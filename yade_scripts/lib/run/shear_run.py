"""One sheared run: build from a scene file (or resume), shear, record, checkpoint.

Simple shear at constant volume in a periodic cell (Lees-Edwards equivalent):
velGrad = [[0, gamma_dot, 0], 0, 0], Cell.homoDeform = 2 (boundary velocities
are seen by contacts across the cell), flipFlippable keeps the cell close to
rectangular. gamma is gamma_dot times the time since the start. With pressure > 0
the cell's height follows a servo on Pyy instead (pressure_servo.PressureServo).
All events (records, broken-bond checks, end) are counted in steps from the
start, so that a resumed run takes its rows where an uninterrupted one does, and
in the exact_resume mode repeats it to the byte (see sync).
"""
import io
import json
import math
import os
import sys
import time
from pathlib import Path

import numpy as np
import yade
from yade import Omega
from yade.minieigenHP import Matrix3, Vector3

from materials import params
from postproc.base.files import write_text_atomic
from postproc.base.fragments import fragment_stats
from postproc.base.runfolder import CHECKPOINT_GLOB, RunFolder, timeseries_columns
from yade_scripts.lib.law import dashpots
from yade_scripts.lib.law.bond_registry import BondRegistry, scan_bonds
from yade_scripts.lib.law.contact_law import (ContactModel, check_dashpot_engine, compact_scene, resolve_sort_trigger,
                                              sort_trigger_engine)
from yade_scripts.lib.run import shear_state
from yade_scripts.lib.run.energy_balance import CHECKED_LAWS, EnergyBalance
from yade_scripts.lib.run.consolidation import ConsolidationError, consolidate
from yade_scripts.lib.run.pressure_servo import PressureServo
from yade_scripts.lib.run.provenance import allocator, now, project_commit
from yade_scripts.lib.run.run_config import (BEFORE_THE_KEY, ResolvedRun, load_run_config, resolve_run,
                                              same_run)
from yade_scripts.lib.run.vtk_files import write_vtk
from yade_scripts.lib.scene import scene_builder

O = Omega()
CELL_DEPTH = 10.0  # in d: the periodic cell must be deeper than twice the largest Aabb
# Between records the blow-up check runs at every this many broken-bond checks:
# a record checks anyway and writes nothing non-finite, so this only stops a
# failing run early, before it wastes the time to the next record. Where records
# come more often than that (fast rates) the records alone check.
HEALTH_CHECK_EVERY = 10
KICK_STEP_FRACTION = 1e-9  # length of the step that switches the shear on, relative to dt
SYNC_SLOT = "shear_run_sync"


def steps(n):
    """n time steps. O.step() in a loop: each O.run(n, True) costs ~25 ms of thread
    hand-over here (measured: 100 x O.run(20) 4.0 s, 2000 x O.step() 1.05 s)."""
    for _ in range(n):
        O.step()


class RunError(RuntimeError):
    """The run cannot start, or stopped on a numerical failure."""


class ShearRun:
    """A run's life in YADE: consumes one ResolvedRun (see resolved), resolves nothing itself."""

    def __init__(self, run, log=sys.stderr):
        if not isinstance(run, ResolvedRun):
            raise TypeError(f"ShearRun takes a resolved run (shear_run.resolved(config)), not {type(run).__name__}")
        self.run = run
        self.log = log
        self.out = run.config.output_dir
        self.folder = RunFolder(self.out)
        self.wall_time = lambda: 0.0  # seconds of wall time of the run so far; set by execute
        self.registry = None
        # the variant's dashpots: the Python engine (dashpots.Dashpots) or what the compiled laws
        # report (dashpots.CompiledDashpots), if it has dashpots
        self.dashpots = None
        self.energy_check = None  # an EnergyBalance over the first steps of a new run
        self._fragments = None  # (registry.version, FragmentStats)
        self.cluster_id = None
        self.L = None
        self.state = None
        self.servo = None  # constant pressure: the PressureServo, its numbers in state["servo"]
        self.consolidation = None  # a consolidated run's record of its consolidation (consolidation.py)

    # the resolved run's parts, read-only: a changed part is another run (resolve it again)
    config = property(lambda self: self.run.config)
    material = property(lambda self: self.run.material)
    variant = property(lambda self: self.run.variant)
    physics = property(lambda self: self.run.physics)
    identity = property(lambda self: self.run.identity)
    steps_total = property(lambda self: self.run.steps_total)
    steps_per_record = property(lambda self: self.run.steps_per_record)
    check_steps = property(lambda self: self.run.check_steps)
    # exact_resume: sync points are the records where the scene is reloaded from its own
    # serialization (see sync), the only steps where a checkpoint may be taken.
    sync_steps = property(lambda self: self.run.sync_steps)

    # -- files ---------------------------------------------------------------
    @property
    def run_json(self):
        return self.folder.run_json

    @property
    def timeseries(self):
        return self.folder.timeseries

    @property
    def checkpoint_json(self):
        return self.folder.checkpoint_json

    def snapshot_path(self, gamma):
        return self.folder.snapshot(gamma)

    def status(self):
        """'new', 'resume', 'extend' (finished, now asked for a larger gamma_max) or 'finished';
        refuses a folder that holds a different run."""
        if not self.run_json.exists():
            if self.out.exists() and any(self.out.iterdir()):
                raise RunError(f"output folder {self.out} is not empty and holds no run.json")
            return "new"
        recorded = json.loads(self.run_json.read_text())
        changed = same_run(recorded.get("config", {}), self.config.as_dict())
        if recorded.get("identity") != self.identity:
            changed.insert(0, "identity: material, variant or scene parameters (recorded "
                              f"{recorded.get('identity', 'none')}, now {self.identity})")
        if changed:
            raise RunError(f"output folder {self.out} holds a different run (differs in: {', '.join(changed)})")
        if recorded.get("status") == "finished":
            if recorded.get("steps_done", self.steps_total) >= self.steps_total:
                return "finished"
            if not self.checkpoint_json.exists():
                raise RunError(f"output folder {self.out}: finished to gamma {recorded.get('gamma_reached')} "
                               f"without a final checkpoint, cannot extend it to {self.config.gamma_max}")
            status = "extend"
        elif self.checkpoint_json.exists():
            status = "resume"
        else:
            return "new"
        # a folder that re-sorted in the unsheared frame goes on only where it still can (its checkpoints hold the engine)
        resolve_sort_trigger(recorded.get("config", {}).get("sort_trigger", BEFORE_THE_KEY["sort_trigger"]))
        return status

    # -- building ------------------------------------------------------------
    def build(self):
        scene = scene_builder.load_scene(self.config.scene_path)
        if scene.metadata["spec"]["seed"] != self.config.seed:
            raise RunError(f"run seed {self.config.seed} differs from the scene's seed {scene.metadata['spec']['seed']}")
        O.reset()
        O.periodic = True
        L = scene.L
        O.cell.hSize = Matrix3(L, 0, 0, 0, L, 0, 0, 0, CELL_DEPTH)
        O.cell.homoDeform = 2
        model = ContactModel(self.material, self.variant)
        model.register_materials()
        O.engines = model.engines() + ([sort_trigger_engine()] if self.config.sort_trigger == "unsheared" else [])
        O.dt = self.config.dt
        for (x, y), radius, mass in zip(scene.positions, scene.radii, scene.masses):
            body = model.disk((x, y), radius)
            if abs(body.state.mass - mass) > 1e-12 * mass:
                raise RunError(f"scene mass {mass} differs from the material's disk mass {body.state.mass}")
            O.bodies.append(body)
        bonds = model.form_bonds(allowed_pairs=scene.bonds)
        self.set_registry(bonds)
        self.cluster_id = scene.cluster_id
        self.L = L
        self.scene_info = {"preset": scene.metadata["spec"]["preset"], "disks": len(scene.radii),
                           "clusters": int(scene.cluster_id.max()) + 1, "L": L, "bonds_in_scene": len(scene.bonds)}
        if self.config.consolidated:
            self.consolidate()
        self.start_shear(scene)
        servo = self.config.constant_pressure
        # The check guards the bond network's stability limit. Plain disks have none, and their start reads
        # as a gain: thousands of contacts made at once at the packing's overlaps, their dashpot forces
        # counted as spring energy (F^2/2k; measured: 0.104 in 3 steps at 10^-4.5 on the demo scene).
        if self.config.energy_check_steps > 0 and self.variant.unbonded_law in CHECKED_LAWS \
                and self.variant.bonds != "none":
            # energy scale: every disk moving at gamma_dot d relative to its neighbours
            flow_energy = 0.5 * float(np.sum(scene.masses)) * (self.config.shear_rate * self.material.diameter_small) ** 2
            if self.dashpots is None:
                self.energy_check = EnergyBalance(self.config.shear_rate, L * L, self.config.dt, flow_energy, servo)
            else:
                self.energy_check = dashpots.DashpotEnergyBalance(self.dashpots, self.config.shear_rate, L * L,
                                                                  self.config.dt, flow_energy, servo)
        consolidated = self.servo is not None  # its servo goes on, its numbers kept
        self.state = {"iter_start": O.iter, "time_start": O.time, "rows": 0,
                      "bonds_at_last_row": len(self.registry.bonds), "snapshots_done": [],
                      **({"servo": self.state["servo"]} if consolidated else {})}
        if servo:
            if not consolidated:
                self.state["servo"] = {}
                self.start_servo()
            self.servo.refresh_stiffness(self.registry.bonds)

    def start_servo(self):
        self.servo = PressureServo(self.config, self.material, self.variant, self.dashpots, self.state["servo"])

    def consolidate(self):
        """The consolidation before the shear (consolidation.py): its servo starts here and goes on into
        the shear; its steps are counted from its own start (the servo's update phase)."""
        self.state = {"iter_start": O.iter, "servo": {}}
        self.start_servo()
        self.servo.refresh_stiffness(self.registry.bonds)
        try:
            self.consolidation = consolidate(self)
        except ConsolidationError as error:
            raise RunError(f"consolidation failed: {error}") from None

    def set_registry(self, bonds):
        self.registry = BondRegistry(bonds, self.material.Ft0 / self.material.Fn0)
        self._fragments = None
        if self.variant.has_dashpot_engine:
            # on a loaded scene (resume) this finds the saved PyRunner and links it to the new registry
            self.dashpots = dashpots.install(self.registry, self.material, contacts=self.variant.contact_dashpot,
                                             criterion=self.variant.breakage_criterion,
                                             bonds=self.variant.bond_dashpots)
        elif self.variant.uses_compiled_laws:
            self.dashpots = dashpots.CompiledDashpots()

    def start_shear(self, scene):
        """Switch the shear on; the start option sets the velocities it begins with.

        NewtonIntegrator adds velGrad . x to every velocity in the step where
        velGrad changes (homoDeform = 2). That step is made negligibly short;
        the velocities are then set as the start option says.
        """
        rate = self.config.shear_rate
        O.cell.velGrad = Matrix3(0, rate, 0, 0, 0, 0, 0, 0, 0)
        O.cell.flipFlippable = True
        dt = O.dt
        O.dt = dt * KICK_STEP_FRACTION
        O.step()
        O.dt = dt
        ContactModel.stop_blocked_spins(O.bodies)
        start = self.config.start
        if start == "affine":
            return
        if start == "rest":
            for body in O.bodies:
                body.state.vel = Vector3(0, 0, 0)
            return
        # rigid_clusters: each cluster translates with the flow at its centre and spins at -rate/2
        centres = np.asarray(scene.metadata["cluster_centres"])
        pos = np.array([[b.state.pos[0], b.state.pos[1]] for b in O.bodies])
        offset = pos - centres[scene.cluster_id]
        offset -= self.L * np.round(offset / self.L)
        for body, (x, y), (dx, dy) in zip(O.bodies, pos, offset):
            body.state.vel = Vector3(rate * y - 0.5 * rate * dy, -0.5 * rate * dx, 0)
            ContactModel.set_spin(body.state, -0.5 * rate)

    # -- checkpoints ------------------------------------------------------------
    def sync(self, checkpoint):
        """exact_resume: reload the scene from its serialization, writing a checkpoint first if asked.

        A loaded scene orders its interactions (and so sums contact forces)
        differently from the one that was saved; a run resumed from a checkpoint
        would drift from an uninterrupted one at round-off level. Reloading at
        every sync point, checkpoint or not, makes both follow the same sequence,
        at the price of stepping a loaded scene, slower on stock YADE (see run_defaults.toml).
        """
        if checkpoint:
            self.save_checkpoint()
        else:
            O.interactions.serializeSorted = self.config.sorted_reloads
            O.saveTmp(SYNC_SLOT)
            O.loadTmp(SYNC_SLOT)
            compact_scene()

    def checkpoint_at_record(self, done, due):
        """At a record before the end: the default run saves a checkpoint when one is due;
        exact_resume reloads at its sync points, writing the checkpoint there if due, and
        takes none elsewhere. Returns whether a checkpoint was written."""
        if self.config.exact_resume:
            if done % self.sync_steps:
                return False
            self.sync(checkpoint=due)
        elif due:
            self.save_checkpoint()
        return due

    def save_checkpoint(self):
        """Write checkpoint_<iter>.yade.gz; exact_resume: then reload the scene from it (see sync).
        A save leaves the scene in memory as it was (tests/test_shear_run.py: a run that saves at
        every record writes the timeseries of one that never saves)."""
        target = self.folder.checkpoint(O.iter)
        name = target.name
        tmp = self.out / (name + ".tmp.yade.gz")
        O.interactions.serializeSorted = self.config.sorted_reloads
        O.save(str(tmp))
        os.replace(tmp, target)
        if self.config.exact_resume:
            O.load(str(target))
            compact_scene()
        previous = json.loads(self.checkpoint_json.read_text())["file"] if self.checkpoint_json.exists() else None
        state = dict(self.state, file=name, iter=O.iter, cluster_id_file=self.folder.cluster_id.name)
        write_text_atomic(self.checkpoint_json, json.dumps(state, indent=1))  # the commit point
        if previous and previous != name:
            (self.out / previous).unlink(missing_ok=True)

    def resume(self):
        state = json.loads(self.checkpoint_json.read_text())
        O.load(str(self.out / state["file"]))
        compact_scene()
        if O.iter != state["iter"]:
            raise RunError(f"checkpoint {state['file']} is at step {O.iter}, its record says {state['iter']}")
        self.state = {k: state[k] for k in ("iter_start", "time_start", "rows", "bonds_at_last_row", "snapshots_done")}
        self.cluster_id = np.load(self.out / state["cluster_id_file"])
        # the width: fixed, and the first column's until YADE flips a flat cell (cell.cell_height)
        self.L = state["servo"]["width"] if "width" in state.get("servo", {}) else O.cell.hSize[0, 0]
        self.set_registry(scan_bonds(self.material.Ft0 / self.material.Fn0)[0])
        if self.config.constant_pressure:
            self.state["servo"] = state["servo"]  # the servo starts in execute, with the folder's limits
        self.truncate_timeseries(self.state["rows"])

    def truncate_timeseries(self, rows):
        """Keep the header and the first `rows` complete rows: those the checkpoint has seen."""
        lines = self.timeseries.read_text().splitlines(keepends=True) if self.timeseries.exists() else []
        kept = lines[:1 + rows]
        if len(kept) != 1 + rows or not kept[-1].endswith("\n"):
            raise RunError(f"{self.timeseries} has fewer rows than its checkpoint recorded ({rows})")
        write_text_atomic(self.timeseries, "".join(kept))

    # -- recording -------------------------------------------------------------
    def gamma(self):
        return self.config.shear_rate * (O.time - self.state["time_start"])

    def steps_done(self):
        return O.iter - self.state["iter_start"]

    def fragment_stats(self):
        """Fragments of the intact bonds, recomputed only when the bond list changed."""
        if self._fragments is None or self._fragments[0] != self.registry.version:
            self._fragments = (self.registry.version, fragment_stats(len(O.bodies), self.registry.bonds))
        return self._fragments[1]

    def record(self, handle):
        self.registry.refresh()
        broken = self.state["bonds_at_last_row"] - len(self.registry.bonds)
        row = shear_state.Measurement(self.registry.bonds, self.fragment_stats(), self.gamma(),
                                      O.time - self.state["time_start"], self.steps_done(), broken,
                                      self.material.diameter_small,
                                      None if self.dashpots is None else self.dashpots.stress(), self.servo)
        self.check_health(row.values["gamma"], row.finite(), row.values["max_overlap"], row.values["kinetic_energy"])
        handle.write(row.csv_line() + "\n")
        if self.servo is not None:  # after the row, so that a checkpoint taken at this record holds it
            self.servo.refresh_stiffness(self.registry.bonds)
        handle.flush()
        self.state["rows"] += 1
        self.state["bonds_at_last_row"] = len(self.registry.bonds)
        self.take_due_snapshots()
        return row

    def take_due_snapshots(self):
        gamma = self.gamma()
        half_record = 0.5 * self.steps_per_record * self.config.shear_rate * self.config.dt
        for target in self.config.kept_snapshot_strains:
            if target in self.state["snapshots_done"] or gamma < target - half_record:
                continue
            self.write_snapshot(target, gamma)
            self.state["snapshots_done"].append(target)

    def write_snapshot(self, target, gamma):
        path = self.snapshot_path(target)
        path.parent.mkdir(exist_ok=True)
        arrays = shear_state.snapshot_arrays(self.registry, self.cluster_id, gamma, self.L, self.dashpots,
                                             self.config.constant_pressure)
        tmp = path.with_name(path.stem + ".tmp.npz")
        np.savez_compressed(tmp, target_gamma=target, **arrays)
        os.replace(tmp, path)
        if self.config.vtk:
            write_vtk(self.folder.vtk_file(target), arrays, f"{self.out.name} gamma {gamma:.6g}")

    def check_health(self, gamma, finite, overlap, kinetic_energy):
        """Stop on a numerical failure; the failing state is not written as a row."""
        if not finite or not math.isfinite(kinetic_energy):
            raise RunError(f"numerical failure at gamma = {gamma:.4f}: non-finite stress or energy "
                           f"(positions or forces are NaN/inf)")
        if overlap > self.config.max_overlap:
            raise RunError(f"numerical failure at gamma = {gamma:.4f}: overlap {overlap:.3g} d "
                           f"exceeds max_overlap = {self.config.max_overlap} d (time step too large?)")
        per_disk = kinetic_energy / len(O.bodies)
        if per_disk > self.config.max_kinetic_energy_per_disk:
            raise RunError(f"numerical failure at gamma = {gamma:.4f}: fluctuation kinetic energy "
                           f"{per_disk:.3g} kn d^2 per disk exceeds {self.config.max_kinetic_energy_per_disk} "
                           f"(energy growing without bound)")

    def quick_health_check(self):
        """Between records too (every HEALTH_CHECK_EVERY bond checks): two C++ reductions."""
        self.check_health(self.gamma(), True, shear_state.max_overlap_of_smaller_diameter(self.material.diameter_small),
                          shear_state.utils.kineticEnergy())

    # -- running ----------------------------------------------------------------
    def write_run_json(self, **fields):
        data = json.loads(self.run_json.read_text()) if self.run_json.exists() else {}
        data.update(fields)
        write_text_atomic(self.run_json, json.dumps(data, indent=1))

    def execute(self):
        status = self.status()
        if status == "finished":
            print(f"{self.out}: run already finished, nothing to do", file=self.log)
            return "finished"
        self.out.mkdir(parents=True, exist_ok=True)
        wall_start = time.time()
        if status == "new":
            for stale in self.out.glob(CHECKPOINT_GLOB):
                stale.unlink()
            self.build()
            np.save(self.folder.cluster_id, self.cluster_id)
            self.write_run_json(config=self.config.as_dict(), identity=self.identity, physics=self.physics,
                                seed=self.config.seed, status="running",
                                yade_version=yade.config.version, project_commit=project_commit(),
                                allocator=allocator(), started=now(), threads=O.numThreads,
                                steps_total=self.steps_total, scene_info=self.scene_info,
                                snapshot_strains_kept=list(self.config.kept_snapshot_strains),
                                steps_per_record=self.steps_per_record, wall_time_s=0.0, resumes=[],
                                **({} if self.consolidation is None else {"consolidation": self.consolidation}))
            self.timeseries.write_text(",".join(timeseries_columns(self.config.constant_pressure)) + "\n")
        else:
            self.resume()
            recorded = json.loads(self.run_json.read_text())
            if self.config.constant_pressure:
                self.start_servo()
            # the folder's sync points and limits (the resolved run's kept values): see run_config.BOOKKEEPING_KEYS
            here = dict(recorded["config"], **self.run.kept_values(), output=self.config.as_dict()["output"])
            self.write_run_json(config=here, project_commit_on_resume=project_commit(),
                                resumes=recorded.get("resumes", []) + [{"at": now(), "step": self.steps_done(),
                                                                         "allocator": allocator()}])
            if status == "extend":
                config = dict(here, gamma_max=self.config.gamma_max, snapshot_strains=list(self.config.snapshot_strains))
                self.write_run_json(config=config, status="running", steps_total=self.steps_total,
                                    snapshot_strains_kept=list(self.config.kept_snapshot_strains),
                                    extensions=recorded.get("extensions", []) + [
                                        {"at": now(), "from_gamma": recorded.get("gamma_reached"),
                                         "to_gamma_max": self.config.gamma_max}])
            print(f"{self.out}: {'extending' if status == 'extend' else 'resuming'} at gamma = {self.gamma():.4f}"
                  f" (to {self.config.gamma_max:g})", file=self.log)
        previous_wall = json.loads(self.run_json.read_text()).get("wall_time_s", 0.0)
        self.wall_time = lambda: previous_wall + time.time() - wall_start
        try:
            self.loop()
        except RunError as error:
            self.write_run_json(status=f"failed: {error}", wall_time_s=self.wall_time())
            raise
        self.save_checkpoint()
        self.write_run_json(status="finished", finished=now(), wall_time_s=self.wall_time(),
                            steps_done=self.steps_done(), gamma_reached=self.gamma())
        return "finished"

    def loop(self):
        last_checkpoint = last_progress = time.time()
        progress_steps = self.steps_done()
        quick_every = HEALTH_CHECK_EVERY * self.check_steps
        quick_checks = self.steps_per_record > quick_every
        with open(self.timeseries, "a") as handle:
            if self.state["rows"] == 0:
                self.record(handle)
            while self.steps_done() < self.steps_total:
                done = self.steps_done()
                next_record = (done // self.steps_per_record + 1) * self.steps_per_record
                next_check = (done // self.check_steps + 1) * self.check_steps
                target = min(next_record, next_check, self.steps_total)
                self.advance(target - done)
                done = self.steps_done()
                record_due = done % self.steps_per_record == 0 or done == self.steps_total
                if done % self.check_steps == 0 and not record_due:  # a record scans and checks anyway
                    self.registry.update_if_sheared()
                    if quick_checks and done % quick_every == 0:
                        self.quick_health_check()
                if record_due:
                    self.record(handle)
                    now_s = time.time()
                    due = now_s - last_checkpoint >= self.config.checkpoint_interval_s
                    if done < self.steps_total and self.checkpoint_at_record(done, due):
                        # a killed run keeps its wall time, and shows when it last made progress
                        self.write_run_json(wall_time_s=self.wall_time(), last_checkpoint=now(),
                                            steps_done=self.steps_done(), gamma_reached=self.gamma())
                        last_checkpoint = now_s
                    if now_s - last_progress >= self.config.progress_interval_s:
                        self.progress(done, progress_steps, now_s - last_progress)
                        last_progress, progress_steps = now_s, done

    def advance(self, n):
        """n steps; the first energy_check_steps of a new run one at a time, each checked
        against the energy balance (see EnergyBalance)."""
        while n > 0 and self.energy_check is not None:
            self.steps(1)
            n -= 1
            gain = self.energy_check.step()
            if gain > self.config.max_energy_gain:
                raise RunError(f"numerical failure at gamma = {self.gamma():.4f}: the scene gained {gain:.3g} of its "
                               f"energy beyond the boundary's work in {self.energy_check.steps} steps (max_energy_gain "
                               f"= {self.config.max_energy_gain}): the time step is above the limit of the bond or "
                               f"contact network")
            if self.energy_check.steps >= self.config.energy_check_steps:
                self.energy_check = None
        self.steps(n)

    def steps(self, n):
        """n steps; at constant pressure the servo's steps, stopping the run if it cannot hold."""
        if self.servo is None:
            steps(n)
            return
        failure = self.servo_steps(n)
        if failure:
            raise RunError(f"constant pressure failed at gamma = {self.gamma():.4f}: {failure}")

    def servo_steps(self, n):
        """n steps, the servo setting velGrad before each step it is due at (every servo_every steps
        from the start); returns why it cannot hold the cell (the steps stop there), or None."""
        every = self.servo.every
        for _ in range(n):
            if self.steps_done() % every == 0:
                failure = self.servo.update()
                if failure:
                    return failure
            O.step()
        return None

    def progress(self, done, since_steps, seconds):
        rate = (done - since_steps) / seconds
        left = (self.steps_total - done) / rate if rate > 0 else math.inf
        print(f"{self.out.name}: gamma {self.gamma():.3f} of {self.config.gamma_max:g} "
              f"({100 * done / self.steps_total:.1f} %), {rate:.0f} steps/s, "
              f"{rate * len(O.bodies):.2e} disk-steps/s, {len(self.registry.bonds)} bonds, "
              f"about {left / 60:.1f} min left", file=self.log, flush=True)


def resolved(config, variant=None):
    """The one resolution of a run (run_config.resolve_run) with this YADE's answers: the sort
    trigger 'auto' becomes what it can do, and a variant of the compiled law without it is refused
    (one line, exit 2 where the caller exits so). variant: a modified record to run instead."""
    return resolve_run(config, resolve_sort_trigger, check_dashpot_engine, variant)


def built_in(folder, keys):
    """A ShearRun of the run-file keys (its output folder/run, no progress log), written to
    folder/run.toml, checked as any run file is, and built: for the studies that step a run's scene
    with their own loop (dt_switch, impact, approach)."""
    path = Path(folder) / "run.toml"
    path.write_text("".join(f"{k} = {json.dumps(v)}\n" for k, v in dict(keys, output=str(Path(folder) / "run")).items()))
    run = ShearRun(resolved(load_run_config(path)), log=io.StringIO())
    run.out.mkdir(parents=True)
    run.build()
    return run


def prepare(config, program):
    """A ShearRun whose output folder has been checked; exit 2 with one line if it cannot run."""
    try:
        run = ShearRun(resolved(config))
        run.status()
    except (params.ParameterError, RuntimeError) as error:
        print(f"{program}: {error}", file=sys.stderr)
        sys.exit(2)
    return run


def execute_or_exit(run, program):
    """Shear a prepared run; exit 3 with its message on a numerical failure."""
    try:
        run.execute()
    except RunError as error:
        print(f"{program}: {error}", file=sys.stderr)
        sys.exit(3)

