#include "SceneCompactor.hpp"

#include <core/BodyContainer.hpp>
#include <core/InteractionContainer.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <core/State.hpp>
#include <lib/serialization/ObjectIO.hpp>
#include <sstream>

namespace yade {

YADE_PLUGIN((SceneCompactor));

namespace {
	// A copy of *p in a fresh allocation, by a round trip through YADE's binary serialization:
	// exactly what a save and load keeps (copy constructors are no good here: ScGeom binds
	// references to its own members, State holds a mutex).
	template <class T> shared_ptr<T> cloned(const shared_ptr<T>& p)
	{
		if (!p) return p;
		std::stringstream stream;
		ObjectIO::save<shared_ptr<T>, boost::archive::binary_oarchive>(stream, "object", const_cast<shared_ptr<T>&>(p));
		shared_ptr<T> copy;
		ObjectIO::load<shared_ptr<T>, boost::archive::binary_iarchive>(stream, "object", copy);
		return copy;
	}
}

long SceneCompactor::compact()
{
	const shared_ptr<Scene>& scene = Omega::instance().getScene();
	BodyContainer&           bodies(*scene->bodies);
	InteractionContainer&    intrs(*scene->interactions);
	// the old objects (and the hole fillers below) stay alive until every copy is made, so that
	// no copy takes the slot of one of them
	std::vector<shared_ptr<Interaction>> oldIntrs(intrs.begin(), intrs.end());
	std::vector<shared_ptr<Body>>        oldBodies;
	long                                 copied = 0;
	// A loaded scene's interaction slots have holes (YADE loads the collider's potential
	// interactions with each body and then drops them), and new objects fill holes first: a
	// first round of copies takes them, the second, kept, is laid out in one run.
	std::vector<shared_ptr<Interaction>> holeFillers;
	holeFillers.reserve(oldIntrs.size());
	for (const auto& I : oldIntrs)
		holeFillers.push_back(cloned(I));
	for (auto it = intrs.begin(); it != intrs.end(); ++it) {
		const shared_ptr<Interaction>& I = *it;
		shared_ptr<Interaction>        J = cloned(I); // with its geometry and physics
		// not saved: the container's back-reference, the collider's mark and the functor cache
		J->linIx        = I->linIx;
		J->iterLastSeen = I->iterLastSeen;
		J->functorCache = I->functorCache;
		copied += 1 + bool(J->geom) + bool(J->phys);
		const Body::id_t id1 = J->getId1(), id2 = J->getId2();
		if (bodies[id1]) bodies[id1]->intrs[id2] = J;
		if (bodies[id2]) bodies[id2]->intrs[id1] = J;
		*it = J;
	}
	// one kind of object at a time, so that nothing else lands between two bodies (or states ...)
	for (size_t id = 0; id < bodies.size(); ++id) {
		const shared_ptr<Body>& b = bodies[id];
		if (!b || b->isClump() || b->isClumpMember()) continue;
		oldBodies.push_back(b);
		bodies[id] = shared_ptr<Body>(new Body(*b)); // its interaction map, now of the copies, copied too
		++copied;
	}
	for (const auto& b : oldBodies) {
		const shared_ptr<Body>& c = bodies[b->getId()];
		c->state                  = cloned(b->state);
		copied += bool(c->state);
	}
	for (const auto& b : oldBodies) {
		const shared_ptr<Body>& c = bodies[b->getId()];
		c->shape                  = cloned(b->shape);
		copied += bool(c->shape);
	}
	for (const auto& b : oldBodies) {
		const shared_ptr<Body>& c = bodies[b->getId()];
		c->bound                  = cloned(b->bound);
		copied += bool(c->bound);
	}
	return copied;
}

} // namespace yade
