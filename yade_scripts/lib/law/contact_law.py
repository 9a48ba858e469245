"""The paper's bonded-disk contact law built from stock YADE 2023.02a pieces.

Bonds are CohFrictPhys (Law2_ScGeom6D_CohFrictPhys_CohesionMoment) with
normalAdhesion = Fn0, shearAdhesion = Ft0 and a friction slope Ft0/Fn0 while
intact, which is exactly the paper's envelope |Ft| >= Ft0 (1 + Fn/Fn0).
Every other contact gets the variant's unbonded law (see variants.toml).
The bond registry (bond_registry.py) finds broken bonds and erases their
interactions, so that a broken pair still in contact comes back as an ordinary
unbonded contact (mu, dashpot) instead of sliding on the bond's slope Ft0/Fn0.

A variant with dashpot_engine = "compiled" uses the optional compiled laws of
yade_scripts/plugin/ instead of the two stock Law2 functors: they add the
paper's dashpots in C++ (the Python engine, dashpots.py, then does not run).
"""
import math
import os

import numpy as np
import yade.wrapper
from yade import Omega, utils
from yade.wrapper import (
    CohFrictMat,
    ForceResetter,
    FrictViscoMat,
    Bo1_Sphere_Aabb,
    InsertionSortCollider,
    InteractionLoop,
    Ig2_Sphere_Sphere_ScGeom6D,
    Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
    Ip2_FrictViscoMat_FrictViscoMat_FrictViscoPhys,
    Ip2_ViscElMat_ViscElMat_ViscElPhys,
    Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
    Law2_ScGeom_FrictViscoPhys_CundallStrackVisco,
    Law2_ScGeom_ViscElPhys_Basic,
    MatchMaker,
    NewtonIntegrator,
    ViscElMat,
)
from yade.minieigenHP import Vector3

from materials import params
from postproc.base import paths

O = Omega()

# The compiled laws of yade_scripts/plugin/ (libdashpotlaw.so), present in yade.wrapper only when
# YADE booted with YADE_PREFIX pointing at the plugin's prefix.
COMPILED_BOND_LAW = "Law2_ScGeom6D_CohFrictPhys_DashpotCohesion"
COMPILED_CONTACT_LAW = "Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot"
PLUGIN_PREFIX = str(paths.PLUGIN_PREFIX)


COMPACTOR = "SceneCompactor"


def compact_scene():
    """After a load: copy the scene's interactions, then its bodies, into consecutive memory,
    where the plugin's SceneCompactor is loaded (yade_scripts/plugin/src/SceneCompactor.hpp).
    A loaded scene interleaves them (YADE saves each body with its interactions) and steps
    1.2-2x slower; the copies hold the same values in the same orders, so results do not
    change (tests/test_plugin.py). Without the plugin, nothing happens; returns whether it ran."""
    if not compactor_loaded():
        return False
    getattr(yade.wrapper, COMPACTOR).compact()
    return True


def compactor_loaded():
    """The plugin's SceneCompactor is registered in this YADE."""
    return hasattr(yade.wrapper, COMPACTOR)


SORT_TRIGGER = "ShearFrameSortTrigger"


def sort_trigger_loaded():
    """The plugin's ShearFrameSortTrigger is registered in this YADE."""
    return hasattr(yade.wrapper, SORT_TRIGGER)


def resolve_sort_trigger(value):
    """run_defaults' sort_trigger for this YADE: 'auto' is 'unsheared' where the plugin's
    ShearFrameSortTrigger is loaded, else 'absolute' (YADE's own); 'unsheared' without it is
    refused with one line."""
    if value == "auto":
        return "unsheared" if sort_trigger_loaded() else "absolute"
    if value == "unsheared" and not sort_trigger_loaded():
        raise params.ParameterError(f"sort_trigger = 'unsheared' needs the plugin's {SORT_TRIGGER}: "
                                    f"{why_plugin_missing(SORT_TRIGGER)}")
    return value


def sort_trigger_engine():
    """The engine that goes right after the NewtonIntegrator (yade_scripts/plugin/src/ShearFrameSortTrigger.hpp)."""
    return getattr(yade.wrapper, SORT_TRIGGER)()


def compiled_laws_loaded():
    """The compiled dashpot laws are registered in this YADE (the plugin is built and YADE_PREFIX set)."""
    return hasattr(yade.wrapper, COMPILED_BOND_LAW) and hasattr(yade.wrapper, COMPILED_CONTACT_LAW)


def plugin_built():
    return os.path.exists(os.path.join(PLUGIN_PREFIX, "lib", "x86_64-linux-gnu", "yade-double", "libdashpotlaw.so"))


def why_plugin_missing(what, optional=""):
    """One line: why yade.wrapper has no `what` of the plugin here."""
    if not plugin_built():
        return f"the plugin is not built: make plugin YADE_SRC=/path/to/yade-2023.02a{optional}"
    if hasattr(yade.wrapper, what):
        return None
    if hasattr(yade.wrapper, COMPILED_BOND_LAW):  # loaded, but built before `what` existed
        return f"the plugin was built before {what}: make plugin YADE_SRC=/path/to/yade-2023.02a again"
    return (f"the plugin is built but not loaded: run with YADE_PREFIX={PLUGIN_PREFIX} "
            f"(make sets it; now YADE_PREFIX={os.environ.get('YADE_PREFIX', '(unset)')})")


def why_compiled_laws_missing():
    """One line: why yade.wrapper has no compiled dashpot law here (None if it has them)."""
    if compiled_laws_loaded():
        return None
    return why_plugin_missing(COMPILED_BOND_LAW, " (optional; the default dashpot_engine = 'python' needs nothing)")


def check_dashpot_engine(variant):
    """Refuse, with one line, a variant that needs the compiled law when this YADE has none."""
    if variant.uses_compiled_laws:
        why = why_compiled_laws_missing()
        if why:
            raise params.ParameterError(f"variant {variant.name!r} (dashpot_engine = 'compiled') needs the compiled "
                                        f"dashpot law: {why}")


def is_bond_law(functor):
    """The CohFrictPhys law of a scene: the stock one or the compiled one with dashpots."""
    return isinstance(functor, Law2_ScGeom6D_CohFrictPhys_CohesionMoment) or \
        type(functor).__name__ == COMPILED_BOND_LAW

# A strength no force here reaches: the cohesion of the bonding step, so that no bond breaks before
# the per-bond thresholds are written (they replace it right after), and the strengths of the
# unbreakable variant's bonds.
_UNBREAKABLE = 1e30
# Length of the one bonding step relative to dt: the bonding step must not
# move the disks (forces then act for dt * this factor only).
_BONDING_STEP_FRACTION = 1e-9

SIZE_SMALL, SIZE_LARGE = 0, 1


class ContactModel:
    """YADE materials and engines for one Material and one Variant.

    Materials are created per disk size, so that every size pair gets the same
    kn, kt and eta whatever rule YADE uses to combine the two materials.
    The variant also decides whether disks may spin and the collider's skin.
    """

    # 2D disks: no motion out of the plane, no spin about x or y; the spin about z
    # is blocked too when the variant has rotations = false.
    PLANAR_DOFS, SPIN_DOF = "zXY", "Z"

    def __init__(self, material, variant):
        self.material = material
        self.variant = variant
        check_dashpot_engine(variant)
        self.bonding_materials = [self._bonding_material(size) for size in (SIZE_SMALL, SIZE_LARGE)]
        self.unbonded_materials = [self._unbonded_material(size) for size in (SIZE_SMALL, SIZE_LARGE)]
        # updateRotations off: the twist and bending it accumulates feed only the moment law, which
        # every material here switches off (momentRotationLaw = False); 4 % of a paper-scene step
        self.ig2 = Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.0, updateRotations=False)
        self.bo1 = Bo1_Sphere_Aabb(aabbEnlargeFactor=1.0)
        self.ip2_cohesive = Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=False, setCohesionOnNewContacts=False)
        self.newton = None

    # -- materials ---------------------------------------------------------
    def radius(self, size):
        return 0.5 * (self.material.diameter_small if size == SIZE_SMALL else self.material.diameter_large)

    def size_of(self, radius):
        threshold = 0.25 * (self.material.diameter_small + self.material.diameter_large)
        return SIZE_SMALL if radius < threshold else SIZE_LARGE

    def _bonding_material(self, size):
        # kn = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2) in YADE: E = kn / R gives kn for every pair.
        m = self.material
        return CohFrictMat(
            young=m.kn / self.radius(size),
            poisson=m.kt_over_kn,
            frictionAngle=math.atan(m.mu),
            normalCohesion=_UNBREAKABLE,
            shearCohesion=_UNBREAKABLE,
            momentRotationLaw=False,
            fragile=True,
            isCohesive=True,
            density=1.0,
            label=f"bond_{size}",
        )

    def _frictvisco_betan(self, size):
        # cn = 2 sqrt(mbar kn) * mean(betan1, betan2) in YADE: betan per size gives
        # eta_n exactly for equal sizes and within 1.4 % for mixed pairs.
        mass = self.material.disk_mass(2 * self.radius(size))
        return self.material.eta_n / (2.0 * math.sqrt(0.5 * mass * self.material.kn))

    def unbonded_eta_n(self, size1, size2):
        """The normal dashpot an unbonded contact of these sizes gets from YADE."""
        m = self.material
        law = self.variant.unbonded_law
        if law == "frictvisco":
            m1, m2 = (m.disk_mass(2 * self.radius(s)) for s in (size1, size2))
            betan = 0.5 * (self._frictvisco_betan(size1) + self._frictvisco_betan(size2))
            return betan * 2.0 * math.sqrt(m1 * m2 / (m1 + m2) * m.kn)
        return m.eta_n if law == "viscel" else 0.0

    def _unbonded_material(self, size):
        m = self.material
        law = self.variant.unbonded_law
        if law == "frictvisco":
            betan = self._frictvisco_betan(size)
            return FrictViscoMat(
                young=m.kn / self.radius(size),
                poisson=m.kt_over_kn,
                frictionAngle=math.atan(m.mu),
                betan=betan,
                density=1.0,
                label=f"frictvisco_{size}",
            )
        if law == "viscel":
            # ViscElMat combines in series: material values are twice the contact ones.
            return ViscElMat(
                kn=2 * m.kn,
                ks=2 * m.kt,
                cn=2 * m.eta_n,
                cs=2 * m.eta_t,
                frictionAngle=math.atan(m.mu),
                density=1.0,
                label=f"viscel_{size}",
            )
        if law == "cohfrict":
            return CohFrictMat(
                young=m.kn / self.radius(size),
                poisson=m.kt_over_kn,
                frictionAngle=math.atan(m.mu),
                normalCohesion=0.0,
                shearCohesion=0.0,
                momentRotationLaw=False,
                isCohesive=False,
                density=1.0,
                label=f"cohfrict_{size}",
            )
        raise ValueError(f"unknown unbonded law {law!r}")

    def register_materials(self):
        for mat in self.bonding_materials + self.unbonded_materials:
            O.materials.append(mat)

    # -- bodies ------------------------------------------------------------
    def disk(self, center, radius):
        """A 2D disk: in-plane motion and spin (unless the variant blocks it), mass and inertia of a disk."""
        size = self.size_of(radius)
        body = utils.sphere(Vector3(center[0], center[1], 0.0), radius, material=self.bonding_materials[size])
        mass = self.material.disk_mass(2 * radius)
        inertia = self.material.disk_inertia(mass, radius)
        body.state.mass = mass
        body.state.inertia = Vector3(inertia, inertia, inertia)
        body.state.blockedDOFs = self.PLANAR_DOFS + ('' if self.variant.rotations else self.SPIN_DOF)
        return body

    @classmethod
    def set_spin(cls, state, spin):
        """Give a disk a spin about z, unless its spin is blocked: YADE keeps a blocked
        velocity as it was set, so a spin set on a disk that cannot spin would last forever."""
        if cls.SPIN_DOF not in state.blockedDOFs:
            state.angVel = Vector3(0, 0, spin)

    @classmethod
    def stop_blocked_spins(cls, bodies):
        """Zero the spin of the disks that cannot spin. The step that switches velGrad on gives
        every body the flow's spin (measured: -gamma_dot/2), blocked DOF or not."""
        for body in bodies:
            if cls.SPIN_DOF in body.state.blockedDOFs:
                body.state.angVel = Vector3(0, 0, 0)

    def use_unbonded_materials(self):
        """After bonding, new contacts must get the unbonded law."""
        for body in O.bodies:
            body.material = self.unbonded_materials[self.size_of(body.shape.radius)]

    # -- engines -----------------------------------------------------------
    def engines(self, extra=()):
        m = self.material
        v = self.variant
        ip2 = [self.ip2_cohesive]
        # traceEnergy: its plastic dissipation jumps when a bond breaks in shear (BondRegistry)
        bond_options = dict(useIncrementalForm=True, always_use_moment_law=False, traceEnergy=True)
        if v.uses_compiled_laws and v.bond_dashpots:
            bond_law = getattr(yade.wrapper, COMPILED_BOND_LAW)(
                etaN=m.eta_n, etaT=m.eta_t, totalForceCriterion=v.breakage_criterion == "total", **bond_options)
        else:
            bond_law = Law2_ScGeom6D_CohFrictPhys_CohesionMoment(**bond_options)
        law2 = [bond_law]
        if v.unbonded_law == "frictvisco":
            ip2.append(Ip2_FrictViscoMat_FrictViscoMat_FrictViscoPhys(
                kn=MatchMaker(algo="val", val=m.kn), kRatio=MatchMaker(algo="val", val=m.kt_over_kn)))
            if v.uses_compiled_laws and v.contact_dashpot:
                law2.append(getattr(yade.wrapper, COMPILED_CONTACT_LAW)(sphericalBodies=True, etaT=m.eta_t))
            else:
                law2.append(Law2_ScGeom_FrictViscoPhys_CundallStrackVisco(sphericalBodies=True))
        elif self.variant.unbonded_law == "viscel":
            ip2.append(Ip2_ViscElMat_ViscElMat_ViscElPhys())
            law2.append(Law2_ScGeom_ViscElPhys_Basic())
        self.newton = NewtonIntegrator(damping=self.variant.newton_damping, gravity=Vector3(0, 0, 0))
        return [
            ForceResetter(),
            InsertionSortCollider([self.bo1], verletDist=self.variant.collider_verlet_dist * m.diameter_small),
            InteractionLoop([self.ig2], ip2, law2),
            self.newton,
            *extra,
        ]

    # -- bonds -------------------------------------------------------------
    def form_bonds(self, allowed_pairs=None):
        """Bond every pair with gap < u d_ij (optionally only the listed pairs).

        One step of negligible length with a detection distance (1 + u) d_ij
        creates the interactions; the per-bond thresholds are then written and
        the detection distance goes back to d_ij. Returns the bonds as an
        (n, 2) int array with id1 < id2. The variant's bonds = 'none' bonds no pair (plain
        disks), 'unbreakable' gives the bonds strengths no force reaches.
        """
        m = self.material
        if self.variant.bonds == "none":  # plain disks: every detected pair is erased below
            allowed_pairs = ()
        allowed = None if allowed_pairs is None else {tuple(sorted(map(int, p))) for p in allowed_pairs}
        dt = O.dt
        self.ig2.interactionDetectionFactor = 1.0 + m.u
        self.bo1.aabbEnlargeFactor = 1.0 + m.u
        self.ip2_cohesive.setCohesionNow = True
        O.dt = dt * _BONDING_STEP_FRACTION
        O.step()
        O.dt = dt
        self.ig2.interactionDetectionFactor = 1.0
        self.bo1.aabbEnlargeFactor = 1.0
        self.ip2_cohesive.setCohesionNow = False
        strengths = (_UNBREAKABLE, _UNBREAKABLE) if self.variant.bonds == "unbreakable" else (m.Fn0, m.Ft0)
        bonds, strangers = [], []
        for inter in O.interactions:
            if not inter.isReal:
                continue
            pair = (min(inter.id1, inter.id2), max(inter.id1, inter.id2))
            if allowed is not None and pair not in allowed:
                strangers.append(pair)
                continue
            phys = inter.phys
            phys.kn = m.kn
            phys.ks = m.kt
            phys.normalAdhesion, phys.shearAdhesion = strengths
            phys.tangensOfFrictionAngle = m.Ft0 / m.Fn0
            phys.fragile = True
            phys.momentRotationLaw = False
            bonds.append(pair)
        for id1, id2 in strangers:  # close pairs of different clusters: never bonded
            O.interactions.erase(id1, id2)
        if allowed is not None:
            missing = allowed - set(bonds)
            if missing:
                raise RuntimeError(f"{len(missing)} listed bonds were not detected by YADE, e.g. {sorted(missing)[0]}")
        self.use_unbonded_materials()
        return np.array(sorted(bonds), dtype=np.int64).reshape(-1, 2)
