// Optional out-of-tree YADE 2023.02a plugin: a collider trigger that ignores the homogeneous shear flow.
//
// In a sheared periodic cell the bounds of InsertionSortCollider live in unsheared coordinates
// (Bo1_Sphere_Aabb: cell->unshearPt(pos) +- a half size widened for the shear), where a disk that
// moves with the flow stands still. NewtonIntegrator::saveMaximaDisplacement triggers a re-sort when
// a disk's absolute displacement pos - Bound::refPos passes its sweep length, the flow's included, so
// the sort runs every verletDist / (gamma_dot L dt) steps whatever the disks do (3 on the paper scene
// at 10^-2.5). Two instances of this engine fix that without changing what the collider finds:
//  - advect = true, placed just before NewtonIntegrator: refPos += dt velGrad refPos, so that the
//    integrator's trigger sees only the displacement relative to the flow;
//  - advect = false, placed just after it: every disk's bound at the current shear (Bo1_Sphere_Aabb's
//    own formula) must still lie inside its stored Aabb; when one does not, Scene::doSort asks the
//    collider to sort at the next step. That is the condition under which the stored bounds hold
//    every pair the stock collider would find, so no contact is missed.
#pragma once

#include <core/GlobalEngine.hpp>

namespace yade {

class ShearedBoundTracker : public GlobalEngine {
public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(ShearedBoundTracker,GlobalEngine,"Collider trigger for sheared periodic cells that ignores the homogeneous flow (see ShearedBoundTracker.hpp). Optional out-of-tree plugin (libdashpotlaw.so).",
		((bool,advect,true,,"true: before NewtonIntegrator, move every Bound::refPos with the homogeneous flow; false: after it, request a sort (Scene::doSort) when a disk's bound at the current shear leaves its stored Aabb."))
		((Real,enlargeFactor,1,,"Bo1_Sphere_Aabb::aabbEnlargeFactor of the scene's bound functor (1 when it does not enlarge)."))
		((long,sortsRequested,0,,"Sorts this (advect = false) instance requested."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(ShearedBoundTracker);

} // namespace yade
