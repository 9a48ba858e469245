"""Consolidation before a constant-pressure shear (run key consolidation_rate > 0).

A scene comes from the packer loose: its clusters do not touch. Sheared at
constant pressure from there, the servo closes the cell while the shear runs, at
its clamp RATE_LIMIT x gamma_dot, and at the fast rates the clusters meet at
speeds that crush them before Pyy has reached P (docs/findings.md, "Constant
pressure"). A laboratory test consolidates first. Here the servo closes the cell
with no shear (velGrad[0][1] = 0), its strain rate clamped to consolidation_rate,
so that two clusters a distance D apart meet at about consolidation_rate x D:
below the speed that breaks a bond on impact (reports/impact.md) when
consolidation_rate x D is. The consolidation ends once Pyy has held P for
consolidation_hold inertial times t_i (a row every t_i): each row within
consolidation_tolerance x P (consolidation_test "each"), or the rows' mean ("mean":
a few rigid grains, whose Pyy swings by more than the tolerance from one t_i to the
next, docs/findings.md); the shear then starts from that packing as any run starts
(start_shear), its time and strain counted from there.

It fails (RunError: exit 3) if the servo cannot hold the cell (its height limits)
or has not consolidated within MAX_CLAMP_STRAIN / consolidation_rate plus the hold:
the time to strain the cell by MAX_CLAMP_STRAIN at its clamp.

The rows (one per t_i: time, Pyy, height, phi, intact bonds, kinetic energy) and a
summary go to run.json ("consolidation"), written with the run's first record. A
run killed while consolidating has no checkpoint yet and starts again from the
scene: the consolidation is deterministic, so the run is the same.
"""
import math
import time

from yade import Omega

from yade_scripts.lib.run import shear_state
from yade_scripts.lib.run.cell import cell_area, cell_height

O = Omega()
# The consolidation gives up once it could have strained the cell by this much at its clamp (e^-1: a
# loose packing of clusters closes by a few tens of per cent).
MAX_CLAMP_STRAIN = 1.0
COLUMNS = ("time", "Pyy", "height", "phi", "intact_bonds", "kinetic_energy", "strain_rate_yy")


class ConsolidationError(Exception):
    """The consolidation cannot reach or hold its pressure (the run stops with exit 3)."""


def held_rows(config, window, hold_rows):
    """How many of the window's rows (the last hold_rows Pyy values or fewer, oldest first) count as held:
    under "each", the trailing rows each within the tolerance; under "mean", hold_rows once the window is
    full and its mean is within it, else 0."""
    band = config.consolidation_tolerance * config.pressure
    if config.consolidation_test == "mean":
        return hold_rows if len(window) == hold_rows and abs(sum(window) / hold_rows - config.pressure) <= band else 0
    held = 0
    for value in reversed(window):
        if abs(value - config.pressure) > band:
            break
        held += 1
    return held


def consolidate(run):
    """Consolidate run's packing (a built ShearRun whose servo exists, no shear yet); returns the
    record run.json keeps: the rows (COLUMNS) and a summary."""
    config, servo, registry = run.config, run.servo, run.registry
    servo.set_mode(0.0, config.consolidation_rate)
    t_i = servo.inertial_time
    row_steps = max(1, round(t_i / config.dt))
    hold_rows = math.ceil(config.consolidation_hold)
    most_steps = math.ceil((MAX_CLAMP_STRAIN / config.consolidation_rate + config.consolidation_hold * t_i) / config.dt)
    start_iter, start_time, start_height = O.iter, O.time, cell_height(servo.width)
    bonds_before = len(registry.bonds)
    rows, within = [], 0
    last_progress = time.time()
    while within < hold_rows:
        if O.iter - start_iter >= most_steps:
            raise ConsolidationError(
                f"not consolidated after {O.time - start_time:.4g} t0: Pyy {servo.pressure():.4g} against "
                f"pressure = {config.pressure:g} (consolidation_tolerance = {config.consolidation_tolerance:g}, "
                f"consolidation_hold = {config.consolidation_hold:g} t_i)")
        done = 0
        while done < row_steps:
            chunk = min(run.check_steps, row_steps - done)
            failure = run.servo_steps(chunk)
            if failure:
                raise ConsolidationError(failure)
            registry.update_if_sheared()
            done += chunk
        registry.refresh()
        pyy = servo.pressure()
        kinetic = shear_state.utils.kineticEnergy()
        run.check_health(0.0, math.isfinite(pyy), shear_state.max_overlap_of_smaller_diameter(
            run.material.diameter_small), kinetic)
        rows.append([O.time - start_time, pyy, cell_height(servo.width), servo.disk_area / cell_area(),
                     len(registry.bonds), kinetic, O.cell.velGrad[1, 1]])
        servo.refresh_stiffness(registry.bonds)
        within = held_rows(config, [r[1] for r in rows[-hold_rows:]], hold_rows)
        if time.time() - last_progress >= config.progress_interval_s:
            last_progress = time.time()
            print(f"{run.out.name}: consolidating, {O.time - start_time:.0f} t0 ({rows[-1][2] / start_height:.3f} of "
                  f"its height), Pyy/P {pyy / config.pressure:.3f}, phi {rows[-1][3]:.3f}, {len(registry.bonds)} "
                  f"bonds, held {within} of {hold_rows} t_i", file=run.log, flush=True)
    servo.shearing(config)
    held = rows[-hold_rows:]
    return {"columns": list(COLUMNS), "rows": rows,
            "time": O.time - start_time, "steps": O.iter - start_iter,
            "strain_yy": math.log(cell_height(servo.width) / start_height),
            "Pyy_held": sum(r[1] for r in held) / len(held), "phi": rows[-1][3],
            "bonds_before": bonds_before, "bonds_after": len(registry.bonds)}
