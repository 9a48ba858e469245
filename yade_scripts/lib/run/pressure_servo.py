"""Shear at constant pressure: a proportional-integral servo of the cell height on the measured Pyy.

The cell's width stays fixed (velGrad[0][0] = velGrad[2][2] = 0) and the shear
runs at gamma_dot (velGrad[0][1]); the servo sets the height's strain rate

    velGrad[1][1] = [(Pyy - P) + (1 / (4 tau)) int (Pyy - P) dt] / (K tau),   tau = servo_response x t_i,

Pyy the Eq. 4 stress the time series records (compression positive, S the
current cell area, kinetic part and any dashpot part included:
shear_state.stress_tensor), t_i = d_mean sqrt(rho / P) (materials.params.Material.inertial_time)
and K = dPyy/d(strain_yy) the packing's stiffness. With dPyy/dt = -K velGrad[1][1]
the error Pyy - P then obeys x'' + x' / tau + x / (4 tau^2) = 0, critically damped: it
decays as (1 + t / (2 tau)) exp(-t / (2 tau)), tau setting the response. The integral
term removes the offset a proportional servo keeps while the packing compacts (or
dilates) under shear at a steady rate (measured on four lattice clusters: Pyy 9 %
below P with the proportional term alone); it is not integrated while the strain
rate is clamped.

K is estimated at every record (and at the start) from the interactions, as the
affine stiffness

    K(set) = (1/S) sum_c l_y^2 (kn n_y^2 + ks n_x^2),   l = branch, n = l / |l|,

of the unbonded contacts, K_c: a packing of bonded clusters gives way at its
contacts between clusters, its clusters being many times stiffer (the affine
K_c is still an upper bound of the relaxed, non-affine stiffness: the servo
responds in tau or slower). A change of velGrad strains every bond too, at once
(homoDeform): over the first steps the packing answers with K_a, the affine
stiffness of all interactions, bonds included, and a servo whose gain is large
against K_a rings between its clamps (measured with K_c alone on four loose
lattice clusters: Pyy from 0 to 1.6 P in 4 steps). Hence

    K = max(K_c, STABILITY x K_a x servo_every dt / tau, P),

which keeps one update's change of Pyy, as K_a sees it, below 1/STABILITY of the
error; P as the floor lets a packing with no contacts (a gas) compress at the
strain rate (Pyy - P) / (P tau), by e per tau at most. The strain rate is clamped to
RATE_LIMIT x gamma_dot and so that one update (servo_every steps) moves the top of
the cell by at most SKIN_FRACTION of the collider's skin. With Cell.homoDeform = 2 a
change of velGrad shifts every velocity by its change times x in the next step, so
the whole cell follows at once.

Why not YADE's own controllers. PeriTriaxController's stress is Shop::getStress,
the contact stress over the 3D volume Lx Ly Lz without the kinetic part (ours is
the 2D Eq. 4 stress with it; our depth is a dummy 10 d), its update aims to reach
the goal in one step from the mean contact stiffness and is then smoothed by
growDamping and prevGrow, with no stated response time; it also sets every
diagonal velGrad term it controls or holds by strain, fighting the run's own
velGrad. Peri3dController builds the whole velGrad from a symmetric Voigt strain
rate (rot * nonrot), so it cannot keep the Lees-Edwards velGrad[0][1] = gamma_dot with
velGrad[1][0] = 0, and its predictor works from getStress too.

The servo keeps its integral (updated at every update) and K_c and K_a (at every
record) in the run's state, saved in checkpoint.json (json writes floats exactly), and
otherwise reads the scene: a resumed run repeats an uninterrupted one (exact_resume).
"""
import math

from yade import Omega
from yade.minieigenHP import Matrix3

from yade_scripts.lib.run import shear_state
from yade_scripts.lib.run.cell import cell_area, cell_height

O = Omega()
# One update moves the top of the cell by at most this fraction of the collider's skin (verletDist),
# far below what makes the collider sort again.
SKIN_FRACTION = 0.1
# The servo never strains the cell faster than this many times the shear does: a loose start is closed
# at the shear's own velocities (gamma_dot L), not at impacts that would crush clusters the shear would not
# (measured without it: four lattice clusters met at 0.034 d/t0, their contacts' dashpots storing 7e-3 kn d^2).
# Not gentle enough for the demo scene's clusters: closed at this clamp they lose 70 % of their bonds before
# Pyy reaches P (docs/findings.md, constant pressure): consolidation_rate consolidates them first (consolidation.py).
RATE_LIMIT = 1.0
# The integral term's time in tau: 4 makes the loop on a stiffness K critically damped (both roots -1/(2 tau)).
INTEGRAL_TIMES = 4.0
# K is at least this many times the one that would cancel the error in one update against K_a.
STABILITY = 2.0
# The periodic collider needs a cell longer than this many largest body spans (PeriTriaxController's check).
COLLIDER_SPANS = 2.1


class PressureServo:
    """The servo of one constant-pressure run; state: the run's dict of the servo's saved numbers."""

    def __init__(self, config, material, variant, dashpots, state):
        self.target = config.pressure
        self.shear_rate = config.shear_rate
        self.inertial_time = material.inertial_time(config.pressure)
        self.tau = config.servo_response * self.inertial_time
        self.every = config.servo_every
        self.dashpots = dashpots
        self.state = state
        skin = variant.collider_verlet_dist * material.diameter_small
        self.max_step = SKIN_FRACTION * skin
        radii = [b.shape.radius for b in O.bodies]
        self.disk_area = math.fsum(math.pi * r * r for r in radii)
        # a disk's Aabb spans its diameter and the skin on either side
        self.min_height = COLLIDER_SPANS * (2 * max(radii) + 2 * skin)
        # the horizontal period (a folder from before the key takes hSize[0][0] at its resume: right unless
        # YADE had flipped the first column by then)
        state.setdefault("width", O.cell.hSize[0, 0])
        self.width = state["width"]
        state.setdefault("start_height", cell_height(self.width))
        self.max_height = config.max_height_ratio * state["start_height"]
        self.strain_rate = O.cell.velGrad[1, 1]
        self.rate_cap = RATE_LIMIT * self.shear_rate

    def set_mode(self, shear_rate, rate_cap):
        """The shear rate the servo keeps in velGrad[0][1] and its clamp on |velGrad[1][1]| (the
        consolidation runs it with no shear at its own clamp)."""
        self.shear_rate = shear_rate
        self.rate_cap = rate_cap

    def shearing(self, config):
        """Back to the run's shear at its clamp, RATE_LIMIT x gamma_dot."""
        self.set_mode(config.shear_rate, RATE_LIMIT * config.shear_rate)

    def pressure(self):
        return shear_state.stress_tensor(None if self.dashpots is None else self.dashpots.stress())[0][1, 1]

    def refresh_stiffness(self, bonds):
        """K_c and K_a of the module's note; bonds: the intact bonds' pairs (left out of K_c)."""
        bonded = {(int(a), int(b)) for a, b in bonds}
        contacts = everything = 0.0
        for inter in O.interactions.all(True):
            geom, phys = inter.geom, inter.phys
            n = geom.normal
            branch = geom.refR1 + geom.refR2 - geom.penetrationDepth
            k = (branch * n[1]) ** 2 * (phys.kn * n[1] ** 2 + phys.ks * n[0] ** 2)
            everything += k
            if (min(inter.id1, inter.id2), max(inter.id1, inter.id2)) not in bonded:
                contacts += k
        area = cell_area()
        self.state["stiffness_contacts"] = contacts / area
        self.state["stiffness_affine"] = everything / area

    def stiffness(self):
        """K of the module's note."""
        stable = STABILITY * self.state["stiffness_affine"] * self.every * O.dt / self.tau
        return max(self.state["stiffness_contacts"], stable, self.target)

    def update(self):
        """Set velGrad[1][1] from the current Pyy; returns why the run cannot go on, or None."""
        height = cell_height(self.width)
        if height < self.min_height:
            return (f"the cell height {height:.4g} d fell below {COLLIDER_SPANS} x the largest body span "
                    f"({self.min_height:.4g} d): pressure = {self.target:g} collapses the packing")
        if height > self.max_height:
            return (f"the cell height {height:.4g} d exceeds max_height_ratio x its start "
                    f"({self.max_height:.4g} d): pressure = {self.target:g} cannot hold the packing together")
        p = self.pressure()
        if not math.isfinite(p):
            return f"non-finite stress Pyy = {p} at the servo"
        error = p - self.target
        integral = self.state.get("integral", 0.0)
        rate = (error + integral / (INTEGRAL_TIMES * self.tau)) / (self.stiffness() * self.tau)
        limit = min(self.max_step / (height * O.dt * self.every), self.rate_cap)
        self.strain_rate = max(-limit, min(limit, rate))
        if self.strain_rate == rate:  # no wind-up while clamped
            self.state["integral"] = integral + error * self.every * O.dt
        O.cell.velGrad = Matrix3(0, self.shear_rate, 0, 0, self.strain_rate, 0, 0, 0, 0)
        return None

    def columns(self, stress):
        """The constant-pressure columns of a row (runfolder.PRESSURE_COLUMNS) from its stress tensor.
        mu = -Pxy / Pyy: positive for a forward shear (Pxy < 0, compression positive); nan while Pyy <= 0."""
        pyy = stress[1, 1]
        return {"mu": -stress[0, 1] / pyy if pyy > 0 else math.nan, "phi": self.disk_area / cell_area(),
                "height": cell_height(self.width), "inertial_number": self.shear_rate * self.inertial_time,
                "strain_rate_yy": O.cell.velGrad[1, 1], "stiffness": self.stiffness()}
