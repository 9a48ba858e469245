"""Independent reference for a binary collision of two free disks.

A plain explicit integration, at a time step far below YADE's, of the force
model each realisation claims to implement. It gives the restitution
coefficients a realisation should produce, to compare with YADE's.
"""
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ForceModel:
    kn: float
    kt: float
    eta_n: float
    eta_t: float
    mu: float
    clamp_normal: bool      # total normal force never tensile (ViscElPhys)
    viscous_when_sliding: bool  # tangential dashpot kept while sliding (paper)
    newton_damping: float = 0.0  # YADE NewtonIntegrator's non-viscous damping


def paper_model(material):
    return ForceModel(material.kn, material.kt, material.eta_n, material.eta_t, material.mu,
                      clamp_normal=False, viscous_when_sliding=True)


def variant_model(material, variant):
    """The force model of an unbonded contact in a variant, as YADE's source implements it."""
    law = variant.unbonded_law
    damping = variant.newton_damping
    if law == "frictvisco":
        return ForceModel(material.kn, material.kt, material.eta_n, 0.0, material.mu, False, False, damping)
    if law == "viscel":
        return ForceModel(material.kn, material.kt, material.eta_n, material.eta_t, material.mu, True, False, damping)
    if law == "cohfrict":
        return ForceModel(material.kn, material.kt, 0.0, 0.0, material.mu, False, False, damping)
    raise ValueError(f"unknown unbonded law {law!r}")


def non_viscous_damping(force, velocity, mass, dt, damping):
    """YADE's NewtonIntegrator damping, per component: f (1 - damping sign(f v))."""
    if damping == 0:
        return force
    predicted = velocity + 0.5 * dt * force / mass
    return force * (1.0 - damping * np.sign(force * predicted))


def contact_point_velocities(x1, x2, v1, v2, w1, w2, r1, r2):
    """Normal and tangential relative velocity (2 relative to 1) at the contact point."""
    n = (x2 - x1) / np.linalg.norm(x2 - x1)
    t = np.array([-n[1], n[0]])
    # omega x (r n) in 2D is omega * r * t
    vc = (v2 - w2 * r2 * t) - (v1 + w1 * r1 * t)
    return float(vc @ n), float(vc @ t)


def restitution(before, after):
    """Normal and tangential restitution from (vn, vt) pairs before and after."""
    en = -after[0] / before[0]
    et = -after[1] / before[1] if before[1] != 0 else math.nan
    return en, et


def collide(model, m1, m2, r1, r2, vn, vt, dt, max_time=100.0):
    """Collide two free disks; return (en, et) at the contact point.

    Disk 2 starts touching disk 1 on the x axis with relative velocity
    (vn, vt) (vn < 0 approaching). Inertia of a disk is m r^2 / 2.
    """
    i1, i2 = 0.5 * m1 * r1 ** 2, 0.5 * m2 * r2 ** 2
    x1, x2 = np.zeros(2), np.array([r1 + r2, 0.0])
    v1 = np.array([-vn, -vt]) * m2 / (m1 + m2)
    v2 = np.array([vn, vt]) * m1 / (m1 + m2)
    w1 = w2 = 0.0
    before = contact_point_velocities(x1, x2, v1, v2, w1, w2, r1, r2)
    shear = 0.0  # tangential spring force, along t
    time = 0.0
    started = False
    while time < max_time:
        dist = np.linalg.norm(x2 - x1)
        overlap = r1 + r2 - dist
        if overlap < 0 and started:
            break
        started = started or overlap > 0
        n = (x2 - x1) / dist
        t = np.array([-n[1], n[0]])
        un, ut = contact_point_velocities(x1, x2, v1, v2, w1, w2, r1, r2)
        fn = model.kn * overlap - model.eta_n * un if overlap > 0 else 0.0
        if model.clamp_normal:
            fn = max(fn, 0.0)
        shear -= model.kt * ut * dt
        limit = model.mu * abs(fn)
        viscous = -model.eta_t * ut
        if model.viscous_when_sliding:
            trial = shear + viscous
            if abs(trial) > limit:
                total = math.copysign(limit, trial)
                shear = total - viscous
            else:
                total = trial
        else:
            if abs(shear) > limit:
                shear = math.copysign(limit, shear)
                total = shear
            else:
                total = shear + viscous
        if overlap <= 0:
            # Not touching (the first step starts at zero overlap): no force and no spring
            # history. The cap above, at limit 0, set the spring to -viscous = eta_t vt: kept,
            # that preload made the paper model's et -0.036 instead of +0.009.
            total = fn = shear = 0.0
        force_on_2 = fn * n + total * t
        damp = model.newton_damping
        v1 = v1 + non_viscous_damping(-force_on_2, v1, m1, dt, damp) / m1 * dt
        v2 = v2 + non_viscous_damping(force_on_2, v2, m2, dt, damp) / m2 * dt
        # torque (-r2 n) x F on 2 and (r1 n) x (-F) on 1: both -r * Ft
        w1 += float(non_viscous_damping(np.array(-r1 * total), w1, i1, dt, damp)) / i1 * dt
        w2 += float(non_viscous_damping(np.array(-r2 * total), w2, i2, dt, damp)) / i2 * dt
        x1 = x1 + v1 * dt
        x2 = x2 + v2 * dt
        time += dt
    after = contact_point_velocities(x1, x2, v1, v2, w1, w2, r1, r2)
    return restitution(before, after)


def unclamped_normal_restitution(kn, eta_n, reduced_mass):
    """Closed form en of a linear spring-dashpot allowed to pull (underdamped)."""
    zeta = eta_n / (2.0 * math.sqrt(reduced_mass * kn))
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta ** 2))
