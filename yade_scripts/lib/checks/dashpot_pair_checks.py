"""Pair checks of the Python dashpots (dashpots.py), like pair_checks.py; make verify-contact runs them.

(a) ring-down of a bonded pair (free disks, normal mode) against the damped
    oscillator: zeta = eta_n / (2 sqrt(kn m_eff)), m_eff = m/2;
(b) unbonded head-on en and oblique et (tangential dashpot on contacts) against
    an independent integration of the same force model with disk rotation;
(c) breakage of a bond pulled apart at constant speed V: spring criterion at
    kn e = Fn0, total-force criterion at kn e = Fn0 - eta_n V.
Each check is a pair_checks.CheckResult with its tolerance and the reason for it.
"""
import math

import numpy as np
from yade import Omega
from yade.minieigenHP import Vector3

from materials import params
from postproc.base import reference_contact
from yade_scripts.lib.checks.pair_checks import PairScene, contact_point_relative_velocity, judge
from yade_scripts.lib.law import dashpots
from yade_scripts.lib.law.bond_registry import BondRegistry
from yade_scripts.lib.law.contact_law import SIZE_SMALL

O = Omega()

RINGDOWN_DT = 1.0e-3       # t0; omega_0 dt = 1.4e-3
RINGDOWN_SPEED = 1.0e-3    # d/t0 initial separation speed: peak elongation ~3e-4 d << Fn0/kn = 5e-3
COLLISION_DT = 1.0e-3      # t0, as contact_checks.toml [collision]
REFERENCE_DT = 1.0e-4      # t0, the independent integration (first order: 1e-4 of en)
APPROACH, TANGENTIAL = 0.01, 0.001   # d/t0, as contact_checks.toml [collision]
PULL_SPEED = 2.0e-3        # d/t0: eta_n V = 0.4 Fn0, a break 40 % earlier than the spring's
PULL_DT = 5.0e-3           # t0: kn V dt = 1e-5 = 0.2 % of Fn0 per step


def _scene(material, variant, distance, dt, bonded, contacts=False, criterion="spring", bonds=True):
    scene = PairScene(material, variant, SIZE_SMALL, SIZE_SMALL, distance, dt, bonded=bonded)
    registry = scene.registry
    if registry is None:  # an unbonded pair: an empty registry, for the contact dashpot only
        registry = BondRegistry(np.zeros((0, 2), dtype=np.int64), material.Ft0 / material.Fn0)
    engine = dashpots.install(registry, material, contacts=contacts, criterion=criterion, bonds=bonds)
    return scene, engine


def ringdown(material, variant, with_dashpots=True, dt=RINGDOWN_DT, periods=1.0):
    """Gap history of a bonded pair set vibrating in its normal mode (free disks)."""
    d = material.diameter_small
    scene, engine = _scene(material, variant, d, dt, bonded=True, bonds=with_dashpots)
    O.bodies[0].state.vel = Vector3(-0.5 * RINGDOWN_SPEED, 0, 0)
    O.bodies[1].state.vel = Vector3(0.5 * RINGDOWN_SPEED, 0, 0)
    m_eff = 0.5 * O.bodies[0].state.mass
    omega0 = math.sqrt(material.kn / m_eff)
    steps = int(periods * 2 * math.pi / omega0 / dt * 1.5)
    gaps = np.empty(steps)
    for k in range(steps):
        scene.step()
        if not scene.bonded():
            raise RuntimeError("the ring-down bond broke")
        gaps[k] = O.bodies[1].state.pos[0] - O.bodies[0].state.pos[0] - scene.d_ij
    return gaps, m_eff


def _extrema(series):
    """Values and indices of the local extrema (sign changes of the increment)."""
    inc = np.diff(series)
    turns = np.flatnonzero(np.sign(inc[1:]) != np.sign(inc[:-1])) + 1
    return series[turns], turns


def check_ringdown(material, variant):
    gaps, m_eff = ringdown(material, variant)
    zeta = material.eta_n / (2 * math.sqrt(material.kn * m_eff))
    omega_d = math.sqrt(material.kn / m_eff) * math.sqrt(1 - zeta ** 2)
    values, at = _extrema(gaps)
    # half-cycle amplitude ratio exp(-pi zeta / sqrt(1 - zeta^2)) and half period pi / omega_d
    ratio = abs(values[1] / values[0])
    expected_ratio = math.exp(-math.pi * zeta / math.sqrt(1 - zeta ** 2))
    half_period = (at[1] - at[0]) * RINGDOWN_DT
    stock, _ = ringdown(material, variant, with_dashpots=False)
    stock_values, _ = _extrema(stock)
    return [
        judge("bond ring-down: log decrement per half cycle", -math.log(ratio), -math.log(expected_ratio), 0.01,
              note=f"zeta = {zeta:.4f}; amplitude ratio {ratio:.5f} vs {expected_ratio:.5f}; tolerance 1 %: the "
                   f"dashpot sees velocities half a step behind (omega dt = {omega_d * RINGDOWN_DT:.1e}) and an "
                   f"extremum is located to one step; stock bond (no dashpot): ratio "
                   f"{abs(stock_values[1] / stock_values[0]):.4f}"),
        judge("bond ring-down: damped half period pi/omega_d", half_period, math.pi / omega_d, 0.005,
              note=f"tolerance 0.5 %: one step ({RINGDOWN_DT} t0) in {math.pi / omega_d:.3f} t0 is 0.03 %, the "
                   f"extrema of a damped oscillation are offset from the zero crossings by the same phase"),
    ]


def integrate_collision(material, vn, vt, dt=REFERENCE_DT, cap="dashpot"):
    """Two free small disks, the force model of the dashpot engine with rotation, semi-implicit Euler.

    Normal: kn overlap - eta_n v_n, unclamped, while overlapping. Tangential spring
    incremental, capped alone at mu |Fn| (the law's Coulomb, not in the paper's Eq. 2);
    dashpot -eta_t v_t; if |spring + dashpot| > mu |Fn|:
    cap = "dashpot": the dashpot is cut (what dashpots.py does on top of the law);
    cap = "spring": the spring is reset to cap - dashpot (as postproc.base.reference_contact,
    which has no cap of the spring alone).
    Returns (en, et) at the contact point.
    """
    m = material.disk_mass(material.diameter_small)
    r = 0.5 * material.diameter_small
    inertia = 0.5 * m * r * r
    x1, x2 = np.zeros(2), np.array([2 * r, 0.0])
    v1, v2 = np.array([-vn, -vt]) * 0.5, np.array([vn, vt]) * 0.5
    w1 = w2 = 0.0

    def contact_velocity():
        n = (x2 - x1) / np.linalg.norm(x2 - x1)
        t = np.array([-n[1], n[0]])
        vc = (v2 - w2 * r * t) - (v1 + w1 * r * t)
        return float(vc @ n), float(vc @ t), n, t

    before = contact_velocity()[:2]
    spring, started, time = 0.0, False, 0.0
    while time < 100.0:
        dist = np.linalg.norm(x2 - x1)
        overlap = 2 * r - dist
        if overlap < 0 and started:
            break
        started = started or overlap >= 0
        un, ut, n, t = contact_velocity()
        fn = material.kn * overlap - material.eta_n * un
        limit = material.mu * abs(fn)
        spring -= material.kt * ut * dt
        if abs(spring) > limit:
            spring = math.copysign(limit, spring)
        viscous = -material.eta_t * ut
        total = spring + viscous
        if abs(total) > limit:
            if cap == "dashpot":
                total = math.copysign(limit, total)
            else:
                total = math.copysign(limit, total)
                spring = total - viscous
        force_on_2 = fn * n + total * t
        v1 = v1 - force_on_2 / m * dt
        v2 = v2 + force_on_2 / m * dt
        w1 += -r * total / inertia * dt
        w2 += -r * total / inertia * dt
        x1, x2 = x1 + v1 * dt, x2 + v2 * dt
        time += dt
    after = contact_velocity()[:2]
    return reference_contact.restitution(before, after)


def collide(material, variant, tangential, contacts=True, dt=COLLISION_DT):
    vn, vt = -APPROACH, (TANGENTIAL if tangential else 0.0)
    scene, engine = _scene(material, variant, material.diameter_small, dt, bonded=False, contacts=contacts)
    m1, m2 = (O.bodies[i].state.mass for i in (0, 1))
    O.bodies[0].state.vel = Vector3(-vn * m2 / (m1 + m2), -vt * m2 / (m1 + m2), 0.0)
    O.bodies[1].state.vel = Vector3(vn * m1 / (m1 + m2), vt * m1 / (m1 + m2), 0.0)
    before = contact_point_relative_velocity(scene)
    touched, capped = False, 0
    for _ in range(200000):
        scene.step()
        capped += engine.capped
        touching = scene.interaction() is not None
        if touched and not touching:
            break
        touched = touched or touching
    after = contact_point_relative_velocity(scene)
    return reference_contact.restitution(before, after), capped


def check_restitution(material, variant):
    (en, _), _ = collide(material, variant, tangential=False)
    (_, et), capped = collide(material, variant, tangential=True)
    (_, et_stock), _ = collide(material, variant, tangential=True, contacts=False)
    en_ref, _ = integrate_collision(material, -APPROACH, 0.0)
    _, et_ref = integrate_collision(material, -APPROACH, TANGENTIAL)
    _, et_reset = integrate_collision(material, -APPROACH, TANGENTIAL, cap="spring")
    m, r = material.disk_mass(material.diameter_small), 0.5 * material.diameter_small
    _, et_paper = reference_contact.collide(reference_contact.paper_model(material), m, m, r, r, -APPROACH,
                                            TANGENTIAL, REFERENCE_DT)
    return [
        judge("head-on en, contact dashpots on", en, 0.043, 0.02, expected=en_ref,
              note=f"paper states 0.043 (exp(-pi) = 0.0432); reference integration {en_ref:.4f}; tolerance 2 %: "
                   f"YADE's dt = {COLLISION_DT} gives a 1 % first-order error (contact_checks.toml) and its "
                   f"FrictViscoPhys dashpot uses the ratcheting-free velocity (1 + overlap/d, < 1 %)"),
        judge("oblique et, contact tangential dashpot on", et, 0.043, 0.01, expected=et_ref, kind="absolute",
              note=f"paper states 0.043; reference integration with rotation {et_ref:.4f} (dashpot-cut cap; "
                   f"with the spring reset instead {et_reset:.4f}); Eq. 2 without the law's cap of the spring "
                   f"alone (postproc.base.reference_contact) {et_paper:.4f}; without the added dashpot YADE gives "
                   f"{et_stock:.4f}; {capped} capped contact-steps; absolute 0.01 as pair_checks (et near 0)"),
    ]


def pull_to_break(material, variant, criterion, with_dashpots=True):
    """Kinematic bonded pair pulled at PULL_SPEED. Returns the spring tension kn e and the
    dashpot's tension in the last step the bond carried its force ("spring": the law breaks in
    the step after, applying nothing; "total": the engine's record of the breaking step)."""
    d = material.diameter_small
    scene, engine = _scene(material, variant, d, PULL_DT, bonded=True, criterion=criterion, bonds=with_dashpots)
    scene.kinematic(velocity2=(PULL_SPEED, 0.0))
    last_spring, last_dash = math.nan, math.nan
    for _ in range(int(2 * material.Fn0 / material.kn / (PULL_SPEED * PULL_DT))):
        O.step()
        inter = scene.interaction()
        if inter is not None and type(inter.phys).__name__ == "CohFrictPhys" and not inter.phys.cohesionBroken:
            last_spring = -inter.phys.normalForce.dot(inter.geom.normal)
            forces = engine.bond_forces
            last_dash = -float(forces.force[0] @ forces.normal[0]) if len(forces) else 0.0
        scene.registry.update()
        if not scene.bonded():
            if criterion == "total":
                br = engine.last_breaks
                if br is None or br["iter"] != O.iter - 1:
                    raise RuntimeError("the bond broke, but not by the engine's total-force test")
                return -float(br["Fn_spring"][0]), -float(br["Fn_dashpot"][0])
            return last_spring, last_dash
    raise RuntimeError("the bond never broke")


def check_breakage(material, variant):
    step = material.kn * PULL_SPEED * PULL_DT
    spring, _ = pull_to_break(material, variant, "spring")
    total, dash = pull_to_break(material, variant, "total")
    target = material.Fn0 - material.eta_n * PULL_SPEED
    # spring: the law breaks at the first step with kn e > Fn0 and applies nothing then: the last
    # carried step has kn e in (Fn0 - kn V dt, Fn0]. total: this engine breaks after the first step
    # with kn e + eta V >= Fn0, which carried its force: kn e in [target, target + kn V dt).
    return [
        judge("spring criterion: kn e at break = Fn0 (dashpots on)", spring, material.Fn0, step, kind="absolute",
              expected=material.Fn0 - 0.5 * step,
              note=f"V = {PULL_SPEED}, dt = {PULL_DT}: tolerance kn V dt = {step:.1e}, the step's resolution "
                   f"(last carried step: kn e in (Fn0 - kn V dt, Fn0])"),
        judge("total criterion: kn e at break = Fn0 - eta_n V", total, target, step, kind="absolute",
              expected=target + 0.5 * step,
              note=f"dashpot tension then {dash:.4e} (eta_n V = {material.eta_n * PULL_SPEED:.1e}); tolerance "
                   f"kn V dt = {step:.1e} (breaking step, which carries its force: kn e in [target, target + kn V dt))"),
        judge("total criterion: spring + dashpot at break = Fn0", total + dash, material.Fn0, step, kind="absolute",
              expected=material.Fn0 + 0.5 * step, note="the total force the engine tested"),
    ]


ALL_CHECKS = {"ringdown": check_ringdown, "restitution": check_restitution, "breakage": check_breakage}


def run_all(material=None, variant=None):
    material = material or params.load_material()
    variant = variant or params.load_variant(None)
    results = []
    for check in ALL_CHECKS.values():
        results.extend(check(material, variant))
    dashpots.Dashpots.uninstall()
    return results

