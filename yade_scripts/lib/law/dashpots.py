"""The paper's dashpots (Eq. 1-2) on bonds, and optionally the tangential one on contacts, in Python.

Stock YADE 2023.02a gives a bond (CohFrictPhys) no dashpot at all and an unbonded
contact (FrictViscoPhys) a normal dashpot only. This engine adds, every step,
between the InteractionLoop and the NewtonIntegrator (a PyRunner, iterPeriod 1):

- on every intact bond: F_dash = -eta_n (v.n) n - eta_t v_t, force on body 2
  (minus it on body 1), v the relative velocity of body 2's contact point to
  body 1's (disk spins included; across the periodic boundary the image
  velocity, Cell.intrShiftVel: ScGeom.incidentVel(i, False) computes exactly
  that in C++, with the cell's velGrad times its previous hSize);
- optionally (contacts=True), on every FrictViscoPhys contact: the tangential
  dashpot -eta_t v_t, with the total tangential force (the law's spring,
  phys.shearForce, plus this dashpot) capped at mu |Fn|, Fn the law's normal
  force (spring plus its normal dashpot, phys.normalForce), the very cap the
  law gives its spring. The law has already capped the spring on its own, so
  only the part added here is reduced: with s the spring and d = -eta_t v_t,
  if |s + d| > mu|Fn| the added force is mu|Fn| (s + d)/|s + d| - s. When s and
  d point the same way that is (mu|Fn| - |s|) along the total; when d opposes
  the spring and outweighs it, the total points along d and the added force is
  larger than mu|Fn| - |s| (it is mu|Fn| + |s| along d). The spring's history
  is not touched (the law keeps it at most mu|Fn| by itself).

Torques: the force acts at the contact point, YADE's branch (r_k - pen/2) n from
each centre (the laws' own branch), so the torque about z on either disk is
-(r_k - pen/2) F_t, F_t = F_dash . t, t = (-n_y, n_x). The normal part gives none.

The dashpot forces never enter phys.normalForce / phys.shearForce (the law's
breakage test, Coulomb limit and incremental spring read those): they go to
O.forces only, and are kept here, per interaction, for the stress (stress(),
the Eq. 4 contact part of the dashpots) and the energy balance (dissipation).

Velocities are those YADE's laws see in the same step: the leap-frog
velocities half a step behind the positions.

Breakage criterion (criterion=):
- "spring" (default): the stock law breaks on its spring force (Eq. 3 on
  phys.normalForce / shearForce); the dashpot does not take part.
- "total": Eq. 3 on spring + dashpot: -(Fn_s + Fn_d)/Fn0 + |Ft_s + Ft_d|/Ft0 >= 1.
  install() raises every bond's normalAdhesion / shearAdhesion to 1e30 so that
  the law never breaks a bond (nor caps its shear spring) on the spring force
  alone; this engine tests Eq. 3 on the totals each step and breaks a bond the
  way the law breaks it in shear (CohFrictPhys.SetBreakingState: cohesionBroken
  = True, adhesions 0) and then calls BondRegistry.refresh(), which erases the
  interaction (its "broken in shear, still touching" path) and drops it from the
  bond list, so that the pair comes back as an ordinary FrictViscoPhys contact.
  The bond carries its force (spring and dashpot) in the step where the
  criterion is met and is gone from the next step on.

Between the registry's refreshes a bond can be broken by the law (tension: the
interaction is reset, iterMadeReal -1; shear: cohesionBroken) or even touch
again as an ordinary contact (iterMadeReal after the bonds were made): such
bonds get no bond dashpot; the test is two attribute reads per bond and step.
"""
import __main__
from itertools import compress, repeat
from operator import attrgetter

import numpy as np
from yade import Omega
from yade.minieigenHP import Vector3
from yade.wrapper import FrictViscoPhys, NewtonIntegrator, PyRunner, ScGeom

from yade_scripts.lib.run.cell import cell_area

O = Omega()

CRITERIA = ("spring", "total")
MAIN_NAME = "_yade_dashpots_engine"  # the name the PyRunner's command finds in __main__
PYRUNNER_LABEL = "dashpots"
NEVER_BREAKS = 1e30  # adhesion given to bonds under the "total" criterion: the law never breaks them

_GEOM = attrgetter("geom")
_PHYS = attrgetter("phys")
_NORMAL = attrgetter("normal")
_PEN = attrgetter("penetrationDepth")
_MADE = attrgetter("iterMadeReal")
_BROKEN = attrgetter("cohesionBroken")
_NF = attrgetter("normalForce")
_SF = attrgetter("shearForce")
_ID1 = attrgetter("id1")
_ID2 = attrgetter("id2")


def _xy(vectors):
    """(k, 2) array of the x, y components of a list of minieigen Vector3."""
    flat = np.fromiter((c for v in vectors for c in (v[0], v[1])), dtype=float, count=2 * len(vectors))
    return flat.reshape(-1, 2)


_INCIDENT = ScGeom.incidentVel  # unbound: map() calls it without making a bound method per pair


def _incident(geoms, inters):
    """Relative velocity of 2 to 1 at the contact point, exact branches (avoidGranularRatcheting
    False), with the image velocity Cell.intrShiftVel(cellDist) for a pair across the boundary."""
    return list(map(_INCIDENT, geoms, inters, repeat(False, len(geoms))))


class DashpotForces:
    """The dashpot forces of one step on one set of interactions (bonds or contacts).

    ids1, ids2: bodies; normal (k, 2): unit normal from 1 to 2; distance: centre
    distance r1 + r2 - pen (branch length of the pair, through the image for a
    pair across the boundary); velocity (k, 2): relative velocity of 2 to 1 at
    the contact point used; force (k, 2): dashpot force on body 2 (on body 1: minus it).
    """

    def __init__(self, ids1=(), ids2=(), normal=None, distance=None, velocity=None, force=None):
        self.ids1 = np.asarray(ids1, dtype=np.int64)
        self.ids2 = np.asarray(ids2, dtype=np.int64)
        empty = np.zeros((0, 2))
        self.normal = empty if normal is None else normal
        self.distance = np.zeros(0) if distance is None else distance
        self.velocity = empty if velocity is None else velocity
        self.force = empty if force is None else force

    def __len__(self):
        return len(self.ids1)

    def virial(self):
        """sum over pairs of r_a F_b (2x2), r = x_1 - x_2 the branch, F the force on 1: Eq. 4's sum."""
        if len(self) == 0:
            return np.zeros((2, 2))
        # r = -distance n, force on 1 = -force: r_a F_b = distance n_a force_b
        return (self.distance[:, None] * self.normal).T @ self.force

    def power(self):
        """Work per unit time the dashpot forces do on the relative motion: F . v (<= 0)."""
        return float(np.einsum("ij,ij->", self.force, self.velocity)) if len(self) else 0.0


class Dashpots:
    """Adds the paper's dashpots; see the module docstring. One per scene.

    registry: the run's BondRegistry; material: params' Material (eta_n, eta_t,
    mu, Fn0, Ft0); contacts: also the tangential dashpot on FrictViscoPhys
    contacts; criterion: "spring" or "total".
    """

    def __init__(self, registry, material, contacts=False, criterion="spring", bonds=True):
        if criterion not in CRITERIA:
            raise ValueError(f"criterion must be one of {CRITERIA}, not {criterion!r}")
        self.registry = registry
        self.eta_n = float(material.eta_n)
        self.eta_t = float(material.eta_t)
        self.mu = float(material.mu)
        self.Fn0 = float(material.Fn0)
        self.Ft0 = float(material.Ft0)
        self.bonds_on = bonds
        self.contacts = contacts
        self.criterion = criterion
        self.bond_forces = DashpotForces()
        self.contact_forces = DashpotForces()
        self.dissipation = 0.0      # sum over steps of -F_dash . v dt (>= 0)
        self.broken_by_total = 0    # bonds this engine broke (criterion "total")
        self.steps = 0
        self.last_breaks = None     # the last step's breaks by "total": iter, id1, id2, Fn_spring, Fn_dashpot, Ft_total
        self.capped = 0             # contacts whose tangential dashpot was cut by mu |Fn| in the last step
        self.body_totals = (None, None, None)
        self._source = None         # the registry list this engine's bond arrays were built from
        self._source_version = None  # and the registry's version then
        self._radii = None
        self._radii_of = None

    # -- installation ---------------------------------------------------------------
    def install(self):
        """Put the PyRunner just before the NewtonIntegrator (after the InteractionLoop) and make
        its command find this engine in __main__; raise the adhesions under "total".
        Call again after O.load / loadTmp (the engine list is restored from the file, the
        Python object is not): it finds its PyRunner by label and does not add a second one."""
        setattr(__main__, MAIN_NAME, self)
        engines = list(O.engines)
        if not any(isinstance(e, PyRunner) and e.label == PYRUNNER_LABEL for e in engines):
            at = next(k for k, e in enumerate(engines) if isinstance(e, NewtonIntegrator))
            runner = PyRunner(command=f"{MAIN_NAME}.step()", iterPeriod=1, label=PYRUNNER_LABEL)
            engines.insert(at, runner)
            O.engines = engines
        if self.criterion == "total":
            for phys in self._registry_lists()[1]:
                if hasattr(phys, "normalAdhesion") and not phys.cohesionBroken:
                    phys.normalAdhesion = NEVER_BREAKS
                    phys.shearAdhesion = NEVER_BREAKS
        self._source = None
        return self

    @staticmethod
    def uninstall():
        O.engines = [e for e in O.engines if not (isinstance(e, PyRunner) and e.label == PYRUNNER_LABEL)]
        if hasattr(__main__, MAIN_NAME):
            delattr(__main__, MAIN_NAME)

    # -- bookkeeping -------------------------------------------------------------------
    def _registry_lists(self):
        reg = self.registry
        if not reg._bound_to_this_scene():
            reg._bind()
        return reg._interactions, reg._phys

    def _body_radii(self):
        if self._radii is None or self._radii_of != len(O.bodies):
            self._radii = np.array([b.shape.radius for b in O.bodies])
            self._radii_of = len(O.bodies)
        return self._radii

    def _rebuild(self, inters, phys):
        bonds = self.registry.bonds
        self._source = inters
        self._source_version = self.registry.version
        self._inters = inters
        self._phys = phys
        self._id1 = bonds[:, 0].copy() if len(bonds) else np.zeros(0, np.int64)
        self._id2 = bonds[:, 1].copy() if len(bonds) else np.zeros(0, np.int64)
        radii = self._body_radii()
        self._r1, self._r2 = radii[self._id1], radii[self._id2]

    # -- the step ------------------------------------------------------------------------
    def step(self):
        """Called by the PyRunner every step, after the InteractionLoop, before Newton."""
        self.steps += 1
        dt = O.dt
        fx = fy = tz = None
        n_bodies = len(O.bodies)
        if self.bonds_on:
            fx, fy, tz = self._bond_step(n_bodies, dt)
        if self.contacts:
            cfx, cfy, ctz = self._contact_step(n_bodies, dt)
            if fx is None:
                fx, fy, tz = cfx, cfy, ctz
            elif cfx is not None:
                fx, fy, tz = fx + cfx, fy + cfy, tz + ctz
        self.body_totals = (fx, fy, tz)  # per-body dashpot force x, y and torque z of this step (or None)
        if fx is not None:
            self._apply(fx, fy, tz)

    def _apply(self, fx, fy, tz):
        touched = np.flatnonzero((fx != 0) | (fy != 0) | (tz != 0))
        addF, addT = O.forces.addF, O.forces.addT
        for b, x, y, t in zip(touched.tolist(), fx[touched].tolist(), fy[touched].tolist(), tz[touched].tolist()):
            addF(b, Vector3(x, y, 0.0))
            addT(b, Vector3(0.0, 0.0, t))

    def _bond_step(self, n_bodies, dt):
        inters, phys = self._registry_lists()
        # the registry's lists are new after a rebind, or the same lists with bonds deleted (its version)
        if inters is not self._source or self._source_version != self.registry.version:
            self._rebuild(inters, phys)
        count = len(inters)
        if count == 0:
            self.bond_forces = DashpotForces()
            return None, None, None
        made = np.fromiter(map(_MADE, inters), dtype=np.int64, count=count)
        active = (made >= 0) & (made < self.registry.made_before)
        # Read every bond's cohesionBroken at every step: a bond broken in shear while in tension has
        # no shear force and adds no plastic dissipation, so a test on the dissipation misses it
        # (measured against the compiled law: one such bond gave a 2e-3 d drift in 200 steps).
        flagged = np.fromiter(map(_BROKEN, phys), dtype=bool, count=count)
        active &= ~flagged
        if active.all():
            sel, sel_phys, id1, id2, r1, r2 = inters, phys, self._id1, self._id2, self._r1, self._r2
        else:
            keep = active.tolist()
            sel, sel_phys = list(compress(inters, keep)), list(compress(phys, keep))
            id1, id2, r1, r2 = self._id1[active], self._id2[active], self._r1[active], self._r2[active]
        if not sel:
            self.bond_forces = DashpotForces()
            return None, None, None
        geoms = list(map(_GEOM, sel))
        n = _xy(list(map(_NORMAL, geoms)))
        pen = np.fromiter(map(_PEN, geoms), dtype=float, count=len(geoms))
        v = _xy(_incident(geoms, sel))
        vn = np.einsum("ij,ij->i", v, n)
        vt = v - vn[:, None] * n
        force = -self.eta_n * vn[:, None] * n - self.eta_t * vt
        if self.criterion == "total":
            force, broken = self._total_criterion(sel_phys, n, force, id1, id2)
        else:
            broken = None
        distance = r1 + r2 - pen
        self.bond_forces = DashpotForces(id1, id2, n, distance, v, force)
        self.dissipation -= self.bond_forces.power() * dt
        totals = self._per_body(n_bodies, id1, id2, r1 - 0.5 * pen, r2 - 0.5 * pen, n, force)
        if broken is not None and broken.any():
            for p in compress(sel_phys, broken.tolist()):
                p.cohesionBroken = True   # CohFrictPhys.SetBreakingState, as the law does in shear
                p.normalAdhesion = 0.0
                p.shearAdhesion = 0.0
            self.broken_by_total += int(np.count_nonzero(broken))
            self.registry.refresh()   # erases them (broken, still touching) and drops them from the list
        return totals

    def _total_criterion(self, sel_phys, n, force, id1, id2):
        """Eq. 3 on spring + dashpot: which bonds break now (kept in last_breaks)."""
        spring_n = _xy(list(map(_NF, sel_phys)))
        spring_s = _xy(list(map(_SF, sel_phys)))
        fn_spring = np.einsum("ij,ij->i", spring_n, n)         # > 0 in compression (force on 2 along n)
        fn_dash = np.einsum("ij,ij->i", force, n)
        ft_total = spring_s + force - fn_dash[:, None] * n
        ft = np.hypot(ft_total[:, 0], ft_total[:, 1])
        broken = -(fn_spring + fn_dash) / self.Fn0 + ft / self.Ft0 >= 1.0
        if broken.any():
            self.last_breaks = {"iter": O.iter, "id1": id1[broken], "id2": id2[broken], "Fn_spring": fn_spring[broken],
                                "Fn_dashpot": fn_dash[broken], "Ft_total": ft[broken]}
        return force, broken

    def _contact_step(self, n_bodies, dt):
        inters = [i for i in O.interactions.all(True) if type(i.phys) is FrictViscoPhys]
        if not inters:
            self.contact_forces = DashpotForces()
            self.capped = 0
            return None, None, None
        k = len(inters)
        geoms = list(map(_GEOM, inters))
        phys = list(map(_PHYS, inters))
        id1 = np.fromiter(map(_ID1, inters), dtype=np.int64, count=k)
        id2 = np.fromiter(map(_ID2, inters), dtype=np.int64, count=k)
        radii = self._body_radii()
        r1, r2 = radii[id1], radii[id2]
        n = _xy(list(map(_NORMAL, geoms)))
        pen = np.fromiter(map(_PEN, geoms), dtype=float, count=k)
        v = _xy(_incident(geoms, inters))
        vn = np.einsum("ij,ij->i", v, n)
        vt = v - vn[:, None] * n
        d = -self.eta_t * vt
        spring = _xy(list(map(_SF, phys)))
        normal_force = _xy(list(map(_NF, phys)))
        cap = self.mu * np.hypot(normal_force[:, 0], normal_force[:, 1])
        trial = spring + d
        size = np.hypot(trial[:, 0], trial[:, 1])
        over = size > cap
        self.capped = int(np.count_nonzero(over))
        if self.capped:
            d[over] = trial[over] * (cap[over] / size[over])[:, None] - spring[over]
        distance = r1 + r2 - pen
        self.contact_forces = DashpotForces(id1, id2, n, distance, v, d)
        self.dissipation -= self.contact_forces.power() * dt
        return self._per_body(n_bodies, id1, id2, r1 - 0.5 * pen, r2 - 0.5 * pen, n, d)

    @staticmethod
    def _per_body(n_bodies, id1, id2, l1, l2, n, force):
        """Per-body totals of the forces (on 2: force, on 1: -force) and torques (-l_k F_t)."""
        ft = n[:, 0] * force[:, 1] - n[:, 1] * force[:, 0]
        fx = np.bincount(id2, force[:, 0], n_bodies) - np.bincount(id1, force[:, 0], n_bodies)
        fy = np.bincount(id2, force[:, 1], n_bodies) - np.bincount(id1, force[:, 1], n_bodies)
        tz = -np.bincount(id1, l1 * ft, n_bodies) - np.bincount(id2, l2 * ft, n_bodies)
        return fx, fy, tz

    # -- what the stress and the energy balance read ------------------------------------
    def virial(self):
        """sum over pairs of r_a F_b of the dashpot forces applied in the last step (2x2)."""
        return self.bond_forces.virial() + self.contact_forces.virial()

    def stress(self):
        """The dashpots' share of Eq. 4's contact part (2x2, compression positive, S = cell area),
        to add to shear_state.contact_stress() (which sees phys forces only)."""
        return self.virial() / cell_area()

    def power(self):
        """Power of the last step's dashpot forces on the relative motions (<= 0)."""
        return self.bond_forces.power() + self.contact_forces.power()


def contact_stress_with_dashpots(engine):
    """shear_state.contact_stress() plus the dashpots' part (Eq. 4's contact part in full)."""
    from yade_scripts.lib.run import shear_state
    stress = shear_state.contact_stress()
    return stress if engine is None else stress + engine.stress()


class DashpotEnergyBalance:
    """energy_balance.EnergyBalance with the dashpots: the boundary work uses the
    stress including the dashpot part, and gain() is E - E0 - W + D (D the dissipation this engine
    counted since the reference), which should stay near 0 rather than only below it.
    Same call protocol as EnergyBalance.step()."""

    def __init__(self, engine, shear_rate, area, dt, flow_energy, servo=False):
        from yade_scripts.lib.run.energy_balance import EnergyBalance
        self.engine = engine
        self.inner = EnergyBalance(shear_rate, area, dt, flow_energy, servo)
        self.inner.stress_tensor = self.stress_tensor
        self._dissipation_at_reference = None

    def stress_tensor(self):
        from yade_scripts.lib.run import shear_state
        return contact_stress_with_dashpots(self.engine) + shear_state.kinetic_stress_from_yade()

    def shear_stress(self):
        return self.stress_tensor()[1, 0]

    def step(self):
        """The closed balance (E - E0 - W + D, relative), the start-up check's gain: a time step past
        the limit creates energy whatever the dashpots dissipate. Same protocol as EnergyBalance.step()."""
        self.open_gain = self.inner.step()
        if self.inner.reference is not None and self._dissipation_at_reference is None:
            self._dissipation_at_reference = self.engine.dissipation
        return self.closed_gain()

    @property
    def steps(self):
        return self.inner.steps

    def closed_gain(self):
        """(E - E0 - W + D) relative to E0 + |W| + floor: the balance with the dashpots' dissipation."""
        inner = self.inner
        if inner.reference is None:
            return 0.0
        dissipated = self.engine.dissipation - self._dissipation_at_reference
        gain = inner.energy() - inner.reference - inner.work + dissipated
        return gain / (inner.reference + abs(inner.work) + inner.floor)


class CompiledDashpots:
    """What the shear run reads of the dashpots when the compiled laws of yade_scripts/plugin/ add them
    (variant dashpot_engine = "compiled"): the same stress(), power() and dissipation as Dashpots, read
    from the laws (dashpotStress(), dashpotPower(), dashpotDissipation()), with no engine of its own.

    Not kept: the per-pair forces. bond_forces and contact_forces stay empty, so the per-disk stress
    of a snapshot (shear_state.per_disk_stress) has no dashpot part with this engine (the global
    stress of the timeseries has it). The laws' cumulative dissipation is not saved with the scene:
    this object carries it over a reload (sync), from its last reading; a resumed run starts again
    from 0, as the Python engine does. Both matter only to the start-up energy check, which reads
    it every step of the first steps of a new run."""

    def __init__(self):
        empty = DashpotForces()
        self.bond_forces = empty
        self.contact_forces = empty
        self.body_totals = (None, None, None)
        self._carried = 0.0
        self._last = (None, 0.0, ())   # (repr of the laws read last, their dissipation then, the laws)

    @staticmethod
    def laws():
        """The compiled dashpot law functors of the running scene (bond law, contact law; either may be None)."""
        from yade.wrapper import InteractionLoop
        from yade_scripts.lib.law.contact_law import COMPILED_BOND_LAW, COMPILED_CONTACT_LAW
        bond = contact = None
        for engine in O.engines:
            if isinstance(engine, InteractionLoop):
                for functor in engine.lawDispatcher.functors:
                    name = type(functor).__name__
                    if name == COMPILED_BOND_LAW:
                        bond = functor
                    elif name == COMPILED_CONTACT_LAW:
                        contact = functor
        return tuple(law for law in (bond, contact) if law is not None)

    def virial(self):
        total = np.zeros((2, 2))
        for law in self.laws():
            m = law.dashpotStress()
            total += np.array([[m[0, 0], m[0, 1]], [m[1, 0], m[1, 1]]])
        return total

    def stress(self):
        return self.virial() / cell_area()

    def power(self):
        return float(sum(law.dashpotPower() for law in self.laws()))

    @property
    def dissipation(self):
        laws = self.laws()
        now = float(sum(law.dashpotDissipation() for law in laws))
        key = tuple(map(repr, laws))   # C++ addresses: the old laws are held, so a new one cannot reuse them
        if self._last[0] is not None and key != self._last[0]:
            self._carried += self._last[1]   # the scene was reloaded: new law objects, counting from 0
        self._last = (key, now, laws)
        return self._carried + now


def install(registry, material, contacts=False, criterion="spring", bonds=True):
    """Create, install and return the engine for the running scene."""
    return Dashpots(registry, material, contacts=contacts, criterion=criterion, bonds=bonds).install()

