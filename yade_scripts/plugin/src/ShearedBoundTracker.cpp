// See ShearedBoundTracker.hpp.
#include "ShearedBoundTracker.hpp"
#include <core/Body.hpp>
#include <core/BodyContainer.hpp>
#include <core/Cell.hpp>
#include <core/Scene.hpp>
#include <core/Aabb.hpp>
#include <pkg/common/Sphere.hpp>

namespace yade {

YADE_PLUGIN((ShearedBoundTracker));

void ShearedBoundTracker::action()
{
	if (!scene->isPeriodic) return;
	const Cell& cell = *scene->cell;
	if (advect) {
		// the displacement NewtonIntegrator gives a point moving with the flow in this step
		const Matrix3r flow = scene->dt * cell.velGrad;
		for (const auto& b : *scene->bodies) {
			if (b && b->bound) b->bound->refPos += flow * b->bound->refPos;
		}
		return;
	}
	if (scene->doSort) return; // a sort is already due
	const bool      sheared = cell.hasShear();
	const Vector3r& cos     = cell.getCos();
	for (const auto& b : *scene->bodies) {
		if (!b || !b->bound || !b->shape) continue;
		const Sphere* sphere = dynamic_cast<const Sphere*>(b->shape.get());
		bool          outside = !sphere; // only disks are followed: anything else sorts as the stock trigger would
		if (sphere) {
			// Bo1_Sphere_Aabb::go at the current shear, before its sweep enlargement
			Vector3r       half = Vector3r::Constant((enlargeFactor > 0 ? enlargeFactor : 1.) * sphere->radius);
			const Vector3r ref(half);
			if (sheared) {
				for (int i = 0; i < 3; i++) {
					const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
					half[i1] += .5 * ref[i1] * (1 / cos[i] - 1);
					half[i2] += .5 * ref[i2] * (1 / cos[i] - 1);
				}
			}
			const Vector3r centre = cell.unshearPt(b->state->pos);
			const Aabb*    box    = static_cast<const Aabb*>(b->bound.get());
			outside = ((centre - half).array() < box->min.array()).any() || ((centre + half).array() > box->max.array()).any();
		}
		if (outside) {
			scene->doSort = true;
			++sortsRequested;
			return;
		}
	}
}

} // namespace yade
