"""The list of intact bonds of a running scene, kept up to date from YADE's interactions.

A broken bond still in contact is erased, so that the collider gives the pair
the unbonded law at the next step (mu and the dashpot, not the bond's slope).
"""
from itertools import compress
from operator import attrgetter

import numpy as np
from yade import Omega
from yade.wrapper import CohFrictPhys, InteractionLoop

from yade_scripts.lib.law.contact_law import is_bond_law

O = Omega()
_MADE_REAL = attrgetter("iterMadeReal")
_COHESION_BROKEN = attrgetter("cohesionBroken")
# refresh deletes the lost bonds from its lists in place while they are fewer than 1 / this of them
# (each deletion moves the list's tail), else rebuilds the lists
IN_PLACE_FRACTION = 64


def bond_is_intact(interaction):
    phys = interaction.phys
    return isinstance(phys, CohFrictPhys) and not phys.cohesionBroken


def scan_bonds(bond_slope):
    """One pass over the interactions: intact bonds (sorted (n, 2) array, id1 < id2),
    and broken bonds still in contact (list of pairs).

    A broken bond is a CohFrictPhys flagged cohesionBroken that still has the
    bond's friction slope; in the cohfrict variant ordinary contacts are
    CohFrictPhys too, but with the slope mu.
    """
    ids, broken = [], []
    for inter in O.interactions:
        if not inter.isReal:
            continue
        phys = inter.phys
        if type(phys) is CohFrictPhys:
            if not phys.cohesionBroken:
                ids.append(inter.id1)
                ids.append(inter.id2)
            elif abs(phys.tangensOfFrictionAngle - bond_slope) <= 1e-9 * bond_slope:
                broken.append((min(inter.id1, inter.id2), max(inter.id1, inter.id2)))
    return _sorted_pairs(np.array(ids, dtype=np.int64).reshape(-1, 2)), broken


def _sorted_pairs(pairs):
    pairs = np.sort(pairs, axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]


def cohesive_law():
    """The CohFrictPhys law functor of the running scene's InteractionLoop (the stock
    Law2_ScGeom6D_CohFrictPhys_CohesionMoment or the plugin's compiled copy with dashpots)."""
    for engine in O.engines:
        if isinstance(engine, InteractionLoop):
            for functor in engine.lawDispatcher.functors:
                if is_bond_law(functor):
                    return functor
    raise RuntimeError("the scene has no Law2_ScGeom6D_CohFrictPhys_CohesionMoment")


def _breakage_seen(law):
    """What changes when the law breaks a bond in shear: its plastic dissipation, and for the compiled
    law under the total-force criterion (which never caps the spring) its count of such breaks."""
    breaks = getattr(law, "totalBreaks", None)
    return law.plasticDissipation() if breaks is None else (law.plasticDissipation(), breaks())


class _Gone:
    """Stands for a listed bond whose interaction or bond phys a loaded scene no longer has."""
    iterMadeReal = -1
    cohesionBroken = True
    isReal = False


_GONE = _Gone()


def _bond_phys(interaction):
    phys = interaction.phys if interaction.isReal else None
    return phys if type(phys) is CohFrictPhys else _GONE


class BondRegistry:
    """The list of intact bonds, kept up to date from YADE's interactions.

    A bond is broken when its interaction is gone (tension) or flagged
    cohesionBroken (shear). A broken bond still in contact is erased, so the
    collider gives the pair the unbonded law at the next step.

    The registry holds each listed bond's Interaction and CohFrictPhys objects,
    so that a refresh reads two plain fields per bond (~0.07 us each through
    attrgetter) instead of asking the container for every interaction:
    - the law resets the Interaction of a bond broken in tension (iterMadeReal
      becomes -1), and if the pair touches again the collider reuses that object
      as an ordinary contact, made real after the bond was made;
    - a bond broken in shear keeps its Interaction, and its CohFrictPhys says
      cohesionBroken.
    A loaded scene (sync, resume) has new objects: the registry binds again
    when the scene's first body is no longer the one it bound to.
    """

    def __init__(self, bonds, bond_slope):
        self.bond_slope = bond_slope
        self._dissipation_seen = None
        # Bonds are made before the registry: a younger interaction is an ordinary contact.
        self.made_before = O.iter
        self._set_bonds(np.asarray(bonds, dtype=np.int64).reshape(-1, 2))
        self.initial_count = len(self.bonds)
        self.version = 0  # grows whenever the bond list changes (callers cache on it)

    def _set_bonds(self, bonds):
        self.bonds = bonds
        self._bind()

    def _bind(self):
        """Hold the Interaction and CohFrictPhys of every listed bond in the current scene."""
        # a held Body keeps its address taken, so a loaded scene's first body cannot reuse it
        self._bound_to = O.bodies[0] if len(O.bodies) else None
        self._bound_repr = repr(self._bound_to)
        has, interactions = O.interactions.has, O.interactions
        self._interactions = [interactions[a, b] if has(a, b) else _GONE for a, b in self.bonds.tolist()]
        self._phys = [_bond_phys(inter) for inter in self._interactions]

    def _bound_to_this_scene(self):
        return repr(O.bodies[0] if len(O.bodies) else None) == self._bound_repr

    def update_if_sheared(self):
        """Update only if a bond broke in shear since the last update (cheap test, every few steps).

        A bond that breaks in shear stays a CohFrictPhys contact sliding on the
        bond's slope; the law's plastic dissipation grows while it slides.
        Bonds broken in tension are erased by the law itself and need no hurry.
        """
        if _breakage_seen(cohesive_law()) == self._dissipation_seen:
            return 0
        return self.refresh()

    def refresh(self):
        """Make the bond list exact at this step; return how many broke since the last call."""
        self._dissipation_seen = _breakage_seen(cohesive_law())
        if not self._bound_to_this_scene():
            self._bind()
        count = len(self._interactions)
        made = np.fromiter(map(_MADE_REAL, self._interactions), dtype=np.int64, count=count)
        flagged = np.fromiter(map(_COHESION_BROKEN, self._phys), dtype=bool, count=count)
        gone = (made < 0) | (made >= self.made_before)  # reset by the law, or an ordinary contact since
        lost = np.flatnonzero(gone | flagged)  # flagged and not gone: broken in shear, still touching
        if len(lost) == 0:
            return 0
        for id1, id2 in self.bonds[lost[~gone[lost]]].tolist():
            O.interactions.erase(id1, id2)
        self.bonds = np.delete(self.bonds, lost, axis=0)
        if len(lost) * IN_PLACE_FRACTION < count:
            # a few bonds of thousands: deleting in place (from the end) is cheaper than rebuilding the lists
            for k in lost[::-1].tolist():
                del self._interactions[k]
                del self._phys[k]
        else:
            kept = np.ones(count, dtype=bool)
            kept[lost] = False
            kept = kept.tolist()
            self._interactions = list(compress(self._interactions, kept))
            self._phys = list(compress(self._phys, kept))
        self.version += 1
        return len(lost)

    def update(self):
        """Full scan: drop broken bonds, erase those still in contact; return how many broke."""
        intact, broken_in_contact = scan_bonds(self.bond_slope)
        for id1, id2 in broken_in_contact:
            O.interactions.erase(id1, id2)
        broken = len(self.bonds) - len(intact)
        if broken or not np.array_equal(intact, self.bonds):
            self.version += 1
        self._set_bonds(intact)
        self._dissipation_seen = _breakage_seen(cohesive_law())
        return broken
