// Optional out-of-tree YADE 2023.02a plugin: the collider's re-sort trigger measured in the frame
// its bounds live in.
//
// In a sheared periodic cell the InsertionSortCollider sorts bounds in the unsheared frame
// (Bo1_Sphere_Aabb places each bound at Cell::unshearPt of its body), where a disk moving with the
// imposed shear flow does not move. NewtonIntegrator's trigger compares a disk's displacement since
// its bound was made in absolute coordinates, shear flow included, against the bound's sweep, so
// on a large cell the disks far from y = 0 ask for a re-sort every few steps although their bounds
// still hold them (the paper scene at 10^-2.5: a re-sort every 2 steps, 34 % of a step;
// docs/performance.md). This engine, placed right after NewtonIntegrator, repeats Newton's rule in
// the unsheared frame and overwrites its answer (NewtonIntegrator::maxVelocitySq, which the
// collider reads at the start of the next step): a re-sort when one disk moved its sweep there, or
// when the shear grew a bound's needed half-size past what its sweep allows (the margin below).
#pragma once

#include <core/GlobalEngine.hpp>
#include <pkg/common/InsertionSortCollider.hpp>
#include <pkg/dem/NewtonIntegrator.hpp>

namespace yade {

class ShearFrameSortTrigger : public GlobalEngine {
	shared_ptr<NewtonIntegrator>      newton;
	shared_ptr<InsertionSortCollider> collider;
	std::vector<Vector3r>             reference; // each bound's refPos in the unsheared frame it was made in
	Vector3r                          referenceShearGrowth = Vector3r::Zero(); // the bounds' shear half-size factor then
	int                               colliderRuns         = -1;
	Vector3r                          prevCellSize         = Vector3r(NaN, NaN, NaN);
	void                              findEngines();
	Vector3r                          shearGrowth() const; // per axis, as Bo1_Sphere_Aabb enlarges a sphere's half-size
public:
	void action() override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(ShearFrameSortTrigger, GlobalEngine,
		"Re-sort trigger of the InsertionSortCollider in the unsheared frame of a periodic cell (put it right after NewtonIntegrator; spheres only).",
		((long, withheld, 0, Attr::readonly, "steps on which NewtonIntegrator asked for a re-sort that the unsheared frame did not need"))
		((long, asked, 0, Attr::readonly, "steps on which this engine asked for a re-sort"))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(ShearFrameSortTrigger);

} // namespace yade
