#include "ShearFrameSortTrigger.hpp"

#include <core/BodyContainer.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <pkg/common/Sphere.hpp>
#include <stdexcept>

namespace yade {

YADE_PLUGIN((ShearFrameSortTrigger));

void ShearFrameSortTrigger::findEngines()
{
	for (const auto& e : scene->engines) {
		if (!newton) newton = YADE_PTR_DYN_CAST<NewtonIntegrator>(e);
		if (!collider) collider = YADE_PTR_DYN_CAST<InsertionSortCollider>(e);
	}
	if (!newton || !collider) throw std::runtime_error("ShearFrameSortTrigger: needs a NewtonIntegrator and an InsertionSortCollider in O.engines");
}

Vector3r ShearFrameSortTrigger::shearGrowth() const
{
	Vector3r growth = Vector3r::Zero();
	if (!scene->cell->hasShear()) return growth;
	const Vector3r& cos = scene->cell->getCos();
	for (int i = 0; i < 3; i++) {
		const Real g = .5 * (1 / cos[i] - 1);
		growth[(i + 1) % 3] += g;
		growth[(i + 2) % 3] += g;
	}
	return growth;
}

void ShearFrameSortTrigger::action()
{
	if (!scene->isPeriodic) return;
	if (!newton || !collider) findEngines();
	const Cell&  cell = *scene->cell;
	const size_t n    = scene->bodies->size();
	// Newton's guard for a cell whose size changes (the collider must also run then), repeated
	const Vector3r size    = cell.getSize();
	const Real     cellVSq = math::isnan(prevCellSize[0]) ? 0 : (prevCellSize - size).squaredNorm() / pow(scene->dt, 2);
	prevCellSize           = size;
	if (collider->numAction != colliderRuns || reference.size() != n) {
		// the collider ran at the start of this step: the cell has not moved since it made the bounds
		reference.assign(n, Vector3r(NaN, NaN, NaN));
		for (const auto& b : *scene->bodies)
			if (b && b->bound) reference[b->id] = cell.unshearPt(b->bound->refPos);
		referenceShearGrowth = shearGrowth();
		colliderRuns         = collider->numAction;
	}
	const Vector3r growth = (shearGrowth() - referenceShearGrowth).cwiseMax(Vector3r::Zero());
	bool           sort   = false;
	for (const auto& b : *scene->bodies) {
		if (!b || !b->bound) continue;
		const Sphere* sphere = dynamic_cast<const Sphere*>(b->shape.get());
		if (!sphere || math::isnan(reference[b->id][0])) {
			sort = true; // not a sphere, or a body without a reference bound: the collider decides
			break;
		}
		const Vector3r reach = (cell.unshearPt(b->state->pos) - reference[b->id]).cwiseAbs() + sphere->radius * growth;
		if (reach.maxCoeff() >= b->bound->sweepLength) {
			sort = true;
			break;
		}
	}
	const bool newtonAsked = newton->maxVelocitySq >= 1 || newton->maxVelocitySq == 0;
	newton->maxVelocitySq  = math::max(cellVSq, sort ? Real(2) : Real(0.5));
	if (sort) asked++;
	else if (newtonAsked)
		withheld++;
}

} // namespace yade
