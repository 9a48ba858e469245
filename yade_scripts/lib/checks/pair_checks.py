"""Pair-level scenes that verify the contact law against the paper, one check each.

Every check builds a fresh two-disk scene, runs YADE, and returns a list of
CheckResult. Kinematic disks (all DOFs blocked, velocity imposed) load the
contact quasi-statically; free disks collide for the restitution checks.
"""
import math
from dataclasses import asdict, dataclass

import numpy as np

from yade import Omega
from yade.minieigenHP import Vector3

from materials import params
from postproc.base import reference_contact
from yade_scripts.lib.law.bond_registry import BondRegistry, bond_is_intact
from yade_scripts.lib.law.contact_law import ContactModel, SIZE_LARGE, SIZE_SMALL

O = Omega()
KINEMATIC = "xyzXYZ"


@dataclass
class CheckResult:
    name: str
    measured: float
    paper: float
    expected: float       # what the realisation should give (equals paper unless it cannot)
    tolerance: float
    tolerance_kind: str   # "relative" or "absolute"
    passed: bool
    note: str = ""

    def as_dict(self):
        return asdict(self)


def judge(name, measured, paper, tolerance, expected=None, kind="relative", note=""):
    expected = paper if expected is None else expected
    error = abs(measured - expected)
    if kind == "relative":
        error /= abs(expected)
    return CheckResult(name, measured, paper, expected, tolerance, kind, bool(error <= tolerance), note)


class PairScene:
    """Two disks on the x axis, disk 0 at the origin, with the study's contact model."""

    def __init__(self, material, variant, size1, size2, distance, dt, bonded):
        O.reset()
        self.model = ContactModel(material, variant)
        self.model.register_materials()
        O.engines = self.model.engines()
        O.dt = dt
        r1, r2 = self.model.radius(size1), self.model.radius(size2)
        self.radii = (r1, r2)
        O.bodies.append(self.model.disk((0.0, 0.0), r1))
        O.bodies.append(self.model.disk((distance, 0.0), r2))
        self.registry = None
        if bonded:
            self.registry = BondRegistry(self.model.form_bonds(), material.Ft0 / material.Fn0)
        else:
            self.model.use_unbonded_materials()

    @property
    def d_ij(self):
        return sum(self.radii)

    def kinematic(self, velocity2=(0.0, 0.0), spin1=0.0):
        for body in O.bodies:
            body.state.blockedDOFs = KINEMATIC
        O.bodies[1].state.vel = Vector3(velocity2[0], velocity2[1], 0.0)
        O.bodies[0].state.angVel = Vector3(0.0, 0.0, spin1)

    def interaction(self):
        return O.interactions[0, 1] if O.interactions.has(0, 1) and O.interactions[0, 1].isReal else None

    def forces(self):
        """(Fn, |Ft|) on the pair, Fn > 0 in compression, or None without contact."""
        inter = self.interaction()
        if inter is None:
            return None
        normal = inter.geom.normal
        return inter.phys.normalForce.dot(normal), inter.phys.shearForce.norm()

    def bonded(self):
        inter = self.interaction()
        return inter is not None and bond_is_intact(inter)

    def step(self):
        O.step()
        if self.registry is not None:
            self.registry.update()


def _small(material):
    return material.diameter_small


def check_tension(material, variant, cfg):
    loading = cfg["loading"]
    scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, _small(material), loading["dt"], bonded=True)
    scene.kinematic(velocity2=(loading["pull_speed"], 0.0))
    strongest = 0.0
    for _ in range(loading["max_steps"]):
        scene.step()
        if not scene.bonded():
            break
        strongest = max(strongest, -scene.forces()[0])
    return [judge("tension breaks at Fn0", strongest, material.Fn0, cfg["tension"]["tolerance"])]


def check_shear(material, variant, cfg):
    loading = cfg["loading"]
    results = []
    for ratio in cfg["shear"]["normal_force_ratios"]:
        overlap = ratio * material.Fn0 / material.kn
        scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, _small(material) - overlap, loading["dt"], bonded=True)
        scene.kinematic(spin1=loading["spin_rate"])
        strongest, normal = 0.0, math.nan
        for _ in range(loading["max_steps"]):
            scene.step()
            if not scene.bonded():
                break
            normal, strongest = scene.forces()
        envelope = material.Ft0 * (1.0 + ratio)
        results.append(judge(f"shear breaks at Ft0(1+Fn/Fn0), Fn/Fn0={ratio:+.1f}", strongest, envelope,
                             cfg["shear"]["tolerance"], note=f"held Fn/Fn0 = {normal / material.Fn0:+.4f}"))
    return results


def check_bonded_gap(material, variant, cfg):
    gap = cfg["bonded_gap"]["gap"]
    scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, _small(material) + gap, cfg["loading"]["dt"], bonded=True)
    scene.kinematic()
    scene.step()
    tension = -scene.forces()[0] if scene.bonded() else 0.0
    return [judge(f"bonded pair at gap {gap} d carries kn g", tension, material.kn * gap, cfg["bonded_gap"]["tolerance"])]


def check_stiffness(material, variant, cfg):
    """kn and kt from forces, for bonded and unbonded contacts of the three size pairs."""
    st = cfg["stiffness"]
    dt = cfg["loading"]["dt"]
    results = []
    for size1, size2, label in ((SIZE_SMALL, SIZE_SMALL, "d-d"), (SIZE_SMALL, SIZE_LARGE, "d-1.4d"), (SIZE_LARGE, SIZE_LARGE, "1.4d-1.4d")):
        for bonded in (True, False):
            probe = PairScene(material, variant, size1, size2, 0.0, dt, bonded=False)
            distance = probe.d_ij - st["overlap"]
            scene = PairScene(material, variant, size1, size2, distance, dt, bonded=bonded)
            scene.kinematic()
            while scene.interaction() is None:
                scene.step()
            normal = scene.forces()[0]
            scene.kinematic(velocity2=(0.0, st["tangential_step"] / dt))
            scene.step()
            scene.kinematic()
            scene.step()
            shear = scene.forces()[1]
            kind = "bonded" if bonded else f"unbonded ({variant.unbonded_law})"
            results.append(judge(f"kn {label} {kind}", normal / st["overlap"], material.kn, st["tolerance"]))
            results.append(judge(f"kt {label} {kind}", shear / st["tangential_step"], material.kt, st["tolerance"]))
            if not bonded:
                # approach at speed v: Fn = kn overlap + eta_n v
                speed = st["approach_speed"]
                scene.kinematic(velocity2=(-speed, 0.0))
                scene.step()
                overlap = scene.interaction().geom.penetrationDepth
                eta = (scene.forces()[0] - material.kn * overlap) / speed
                own = scene.model.unbonded_eta_n(size1, size2)
                results.append(judge(f"eta_n {label} {kind}", eta, material.eta_n, st["tolerance"], expected=own,
                                     kind="relative" if own else "absolute"))
    return results


def check_rebond(material, variant, cfg):
    """A broken bond pushed back into contact has no bond and no tensile strength."""
    loading, rb = cfg["loading"], cfg["rebond"]
    speed = loading["pull_speed"]
    scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, _small(material), loading["dt"], bonded=True)
    scene.kinematic(velocity2=(speed, 0.0))

    def gap():
        return O.bodies[1].state.pos[0] - O.bodies[0].state.pos[0] - scene.d_ij

    while gap() < rb["gap_after_break"]:
        scene.step()
    scene.kinematic(velocity2=(-speed, 0.0))
    rebonded = False
    while gap() > -rb["overlap_when_pushed"]:
        scene.step()
        rebonded = rebonded or scene.bonded()
    scene.kinematic(velocity2=(speed, 0.0))
    pull = 0.0
    while gap() < rb["gap_after_break"]:
        scene.step()
        rebonded = rebonded or scene.bonded()
        forces = scene.forces()
        if forces is not None:
            pull = max(pull, -forces[0])
    # The only pull left is the normal dashpot's eta_n v at separation.
    dashpot_pull = scene.model.unbonded_eta_n(SIZE_SMALL, SIZE_SMALL) * speed
    allowed = dashpot_pull * 1.01 + 1e-12  # 1 % for rounding of the pull itself
    return [
        judge("broken bond never forms again", float(rebonded), 0.0, 0.0, kind="absolute",
              note="1 if any bonded interaction was seen after the break"),
        judge("re-contacted broken pair has no tensile strength", pull, 0.0, allowed, kind="absolute",
              note=f"largest tension in units of kn d; allowed: the dashpot's eta_n v = {dashpot_pull:.1e}"),
    ]


def contact_point_relative_velocity(scene):
    b1, b2 = O.bodies[0].state, O.bodies[1].state
    x1, x2 = np.array(b1.pos)[:2], np.array(b2.pos)[:2]
    v1, v2 = np.array(b1.vel)[:2], np.array(b2.vel)[:2]
    return reference_contact.contact_point_velocities(x1, x2, v1, v2, b1.angVel[2], b2.angVel[2], *scene.radii)


def collide_in_yade(material, variant, cfg, tangential, dt=None):
    col = cfg["collision"]
    vn, vt = -col["approach_speed"], (col["tangential_speed"] if tangential else 0.0)
    scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, _small(material), dt or col["dt"], bonded=False)
    m1, m2 = (O.bodies[i].state.mass for i in (0, 1))
    O.bodies[0].state.vel = Vector3(-vn * m2 / (m1 + m2), -vt * m2 / (m1 + m2), 0.0)
    O.bodies[1].state.vel = Vector3(vn * m1 / (m1 + m2), vt * m1 / (m1 + m2), 0.0)
    before = contact_point_relative_velocity(scene)
    touched = False
    for _ in range(cfg["loading"]["max_steps"]):
        scene.step()
        touching = scene.interaction() is not None
        if touched and not touching:
            break
        touched = touched or touching
    after = contact_point_relative_velocity(scene)
    return reference_contact.restitution(before, after), (m1, m2)


def check_restitution(material, variant, cfg):
    col = cfg["collision"]
    results = []
    paper_model = reference_contact.paper_model(material)
    own_model = reference_contact.variant_model(material, variant)
    for tangential in (False, True):
        (en, et), (m1, m2) = collide_in_yade(material, variant, cfg, tangential)
        r = 0.5 * material.diameter_small
        vt = col["tangential_speed"] if tangential else 0.0
        args = (m1, m2, r, r, -col["approach_speed"], vt, col["reference_dt"])
        own_en, own_et = reference_contact.collide(own_model, *args)
        paper_en, paper_et = reference_contact.collide(paper_model, *args)
        if not tangential:
            results.append(judge("head-on restitution en", en, paper_en, col["en_tolerance"], expected=own_en,
                                 note=f"paper's stated en = 0.043; realisation {variant.unbonded_law}"))
        else:
            results.append(judge("oblique restitution et", et, paper_et, col["et_tolerance"], expected=own_et, kind="absolute",
                                 note=f"paper model with disk rotation gives {paper_et:.3f} (stated 0.043); "
                                      f"realisation {variant.unbonded_law}"))
    run_dt = variant.run_dt(params.default_dt())
    (en_run, _), _ = collide_in_yade(material, variant, cfg, False, dt=run_dt)
    head_on = (m1, m2, r, r, -col["approach_speed"], 0.0, col["reference_dt"])
    own_en = reference_contact.collide(own_model, *head_on)[0]
    paper_en = reference_contact.collide(paper_model, *head_on)[0]
    results.append(judge(f"head-on en at the runs' dt = {run_dt:g}", en_run, paper_en, col["en_tolerance_run_dt"],
                         expected=own_en, note=f"the time step's own error: the collision keeps {en_run ** 2:.2%} "
                                               f"of its normal kinetic energy instead of {own_en ** 2:.2%}"))
    return results


def check_sliding(material, variant, cfg):
    sl, loading = cfg["sliding"], cfg["loading"]
    results = []
    # an unbonded contact
    scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, _small(material) - sl["overlap"], loading["dt"], bonded=False)
    scene.kinematic(spin1=loading["spin_rate"])
    for _ in range(sl["slide_steps"]):
        scene.step()
    normal, shear = scene.forces()
    results.append(judge("sliding |Ft|/Fn = mu, unbonded", shear / normal, material.mu, sl["tolerance"]))
    # a bond broken under compression, then sliding on
    overlap = 0.5 * material.Fn0 / material.kn
    scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, _small(material) - overlap, loading["dt"], bonded=True)
    scene.kinematic(spin1=loading["spin_rate"])
    steps = 0
    while scene.bonded() and steps < loading["max_steps"]:
        scene.step()
        steps += 1
    for _ in range(sl["slide_steps"]):
        scene.step()
    normal, shear = scene.forces()
    results.append(judge("sliding |Ft|/Fn = mu, bond broken under compression", shear / normal, material.mu,
                         sl["tolerance"], note=f"bond broke after {steps} steps"))
    return results


def check_inertia(material, variant, cfg):
    ic = cfg["inertia"]
    results = []
    for size, label in ((SIZE_SMALL, "d"), (SIZE_LARGE, "1.4d")):
        O.reset()
        model = ContactModel(material, variant)
        model.register_materials()
        O.engines = model.engines()
        model.newton.damping = 0.0  # measure the inertia itself, not the variant's numerical damping
        O.dt = cfg["loading"]["dt"]
        radius = model.radius(size)
        O.bodies.append(model.disk((0.0, 0.0), radius))
        O.forces.setPermF(0, Vector3(ic["force"], 0.0, ic["force"]))
        O.forces.setPermT(0, Vector3(ic["torque"], ic["torque"], ic["torque"]))
        O.run(ic["steps"], True)
        elapsed = ic["steps"] * O.dt
        state = O.bodies[0].state
        mass = ic["force"] / (state.vel[0] / elapsed)
        inertia = ic["torque"] / (state.angVel[2] / elapsed)
        paper_mass = material.disk_mass(2 * radius)
        results.append(judge(f"mass of a {label} disk", mass, paper_mass, ic["tolerance"]))
        results.append(judge(f"inertia of a {label} disk (m r^2/2)", inertia, 0.5 * paper_mass * radius ** 2, ic["tolerance"]))
        out_of_plane = abs(state.pos[2]) + abs(state.angVel[0]) + abs(state.angVel[1])
        results.append(judge(f"{label} disk stays in plane, spins about z only", out_of_plane, 0.0, 0.0, kind="absolute",
                             note="z displacement + |spin about x| + |spin about y| under out-of-plane loads"))
    return results


ALL_CHECKS = {
    "tension": check_tension,
    "shear": check_shear,
    "bonded_gap": check_bonded_gap,
    "stiffness": check_stiffness,
    "rebond": check_rebond,
    "restitution": check_restitution,
    "sliding": check_sliding,
    "inertia": check_inertia,
}
