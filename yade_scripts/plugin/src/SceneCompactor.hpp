// Optional out-of-tree YADE 2023.02a plugin: a loaded scene laid out in memory like a built one.
//
// A loaded scene runs 1.2-2x slower per step than the scene it was saved from (docs/performance.md,
// "After a reload"): YADE serializes each Body with its interaction map (Body::intrs), so loading
// allocates every Interaction (and its IGeom/IPhys) in the middle of the bodies, and each Body,
// State and Interaction lands on 3-4x more memory pages than in a built scene, where bodies and
// then bonds were allocated one after the other. SceneCompactor.compact() copies the interactions
// (container order) and then the bodies with their State, Shape and Bound (id order) into fresh,
// consecutive allocations and drops the old objects. Each copy is a round trip through YADE's own
// serialization, so it holds what a load holds: the same values, the same container orders, only
// new addresses, so the run's results are unchanged to the byte.
#pragma once

#include <core/Body.hpp>
#include <core/Interaction.hpp>
#include <lib/serialization/Serializable.hpp>

namespace yade {

class SceneCompactor : public Serializable {
public:
	// Returns the number of objects copied (clumps and their members are left in place).
	static long compact();

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(SceneCompactor, Serializable,
		"Copies the current scene's interactions and bodies into consecutive allocations (same values, same orders).",
		/* attrs */, /* ctor */,
		.def("compact", &SceneCompactor::compact, "Copy interactions (container order) then bodies with State, Shape, Bound (id order) into fresh memory; returns the number of objects copied.")
		.staticmethod("compact")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(SceneCompactor);

} // namespace yade
