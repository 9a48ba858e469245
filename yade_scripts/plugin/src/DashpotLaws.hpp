// Optional out-of-tree YADE 2023.02a plugin: the paper's dashpots in compiled laws.
//
// Law2_ScGeom6D_CohFrictPhys_DashpotCohesion: a renamed copy of
//   Law2_ScGeom6D_CohFrictPhys_CohesionMoment (pkg/dem/CohesiveFrictionalContactLaw.cpp, tag 2023.02a)
//   that, on an intact bond (!cohesionBroken), adds the dashpot
//     F_d = -etaN (v.n) n - etaT v_t          (force on body 2; minus it on body 1)
//   to the force it APPLIES (never to phys.normalForce / shearForce).
// Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot: a renamed copy of
//   Law2_ScGeom_FrictViscoPhys_CundallStrackVisco (pkg/dem/FrictViscoPM.cpp) adding the tangential
//   dashpot -etaT v_t, the total tangential force (spring + dashpot) capped at tan(phi)|phys.normalForce|.
//
// v: relative velocity of body 2's contact point to body 1's, spins included, exact branches
// (ScGeom::getIncidentVel(..., avoidGranularRatcheting=false)), across a periodic boundary with
// the image velocity Cell::intrShiftVel(cellDist). With etaN = etaT = 0 (and totalForceCriterion
// false) both laws run the stock code path unchanged.
//
// Both laws keep, per OpenMP thread and per step, the dashpot part of the stress
// (sum over pairs of (x2 + shift - x1) (x) F_d = (x1 - x2) (x) F_on_1) and the dashpot power
// (sum F_d . v), and a cumulative dashpot dissipation (sum -F_d . v dt).
#pragma once

#include <lib/base/openmp-accu.hpp>
#include <core/Dispatching.hpp>
#include <pkg/dem/CohesiveFrictionalContactLaw.hpp>
#include <pkg/dem/FrictViscoPM.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <vector>

namespace yade {

// Per-thread, per-step sums, reset lazily: a thread zeroes its own slot the first time it adds
// in a new iteration, so no serial hook is needed and no two threads share a slot.
class DashpotStepSums {
	struct alignas(64) Slot {
		long     iter = -1;
		Matrix3r stress;
		Real     power  = 0;
		long     capped = 0;
		long     count  = 0;
		Slot()
		        : stress(Matrix3r::Zero())
		{
		}
	};
	std::vector<Slot> slots;

public:
	DashpotStepSums();
	Slot& here(long iter)
	{
#ifdef YADE_OPENMP
		Slot& s = slots[omp_get_thread_num()];
#else
		Slot& s = slots[0];
#endif
		if (s.iter != iter) {
			s.iter = iter;
			s.stress.setZero();
			s.power  = 0;
			s.capped = 0;
			s.count  = 0;
		}
		return s;
	}
	// the latest iteration any thread added in (-1: never)
	long     lastIter() const;
	// sums of the latest iteration; zero if it is older than sceneIter - 1 (nothing added in the last step)
	Matrix3r stress(long sceneIter) const;
	Real     power(long sceneIter) const;
	long     capped(long sceneIter) const;
	long     count(long sceneIter) const;
};

class Law2_ScGeom6D_CohFrictPhys_DashpotCohesion : public LawFunctor {
public:
	OpenMPAccumulator<Real> plasticDissipation;
	OpenMPAccumulator<Real> dashpotDissipation;
	OpenMPAccumulator<int>  totalBreaks;
	int                     getTotalBreaks() const { return (int)totalBreaks; }
	DashpotStepSums         stepSums;
	long                    sceneIter() const;
	Real                    normElastEnergy();
	Real                    shearElastEnergy();
	Real                    bendingElastEnergy();
	Real                    twistElastEnergy();
	Real                    totalElastEnergy();
	Real                    getPlasticDissipation() const;
	void                    initPlasticDissipation(Real initVal = 0);
	Real                    getDashpotDissipation() const { return (Real)dashpotDissipation; }
	void                    initDashpotDissipation(Real initVal = 0)
	{
		dashpotDissipation.reset();
		dashpotDissipation += initVal;
	}
	Matrix3r getDashpotStress() const { return stepSums.stress(sceneIter()); }
	Real     getDashpotPower() const { return stepSums.power(sceneIter()); }
	long     getDashpotCount() const { return stepSums.count(sceneIter()); }
	long     getDashpotIter() const { return stepSums.lastIter(); }
	bool     go(shared_ptr<IGeom>& _geom, shared_ptr<IPhys>& _phys, Interaction* I) override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom6D_CohFrictPhys_DashpotCohesion,LawFunctor,"Copy of :yref:`Law2_ScGeom6D_CohFrictPhys_CohesionMoment` (2023.02a) adding, on intact bonds (cohesionBroken false), the dashpots $F_d=-\\eta_n (v\\cdot n)n-\\eta_t v_t$ to the applied force only (phys.normalForce/shearForce stay the spring's). Optional out-of-tree plugin (libdashpotlaw.so).",
		((bool,neverErase,false,,"Keep interactions even if particles go away from each other (only in case another constitutive law is in the scene, e.g. :yref:`Law2_ScGeom_CapillaryPhys_Capillarity`)"))
		((bool,always_use_moment_law,false,,"If true, use bending/twisting moments at all contacts. If false, compute moments only for cohesive contacts. Both cases also require :yref:`CohFrictPhys::momentRotationLaw` to be true."))
		((bool,shear_creep,false,,"activate creep on the shear force, using :yref:`CohesiveFrictionalContactLaw::creep_viscosity`."))
		((bool,twist_creep,false,,"activate creep on the twisting moment, using :yref:`CohesiveFrictionalContactLaw::creep_viscosity`."))
		((bool,traceEnergy,false,,"Define the total energy dissipated in plastic slips at contacts."))
		((bool,useIncrementalForm,false,,"use the incremental formulation to compute bending and twisting moments."))
		((int,shearDissipIx,-1,(Attr::hidden|Attr::noSave),"Index for shear dissipation (with O.trackEnergy)"))
		((int,bendingDissipIx,-1,(Attr::hidden|Attr::noSave),"Index for bending dissipation (with O.trackEnergy)"))
		((int,twistDissipIx,-1,(Attr::hidden|Attr::noSave),"Index for twist dissipation (with O.trackEnergy)"))
		((int,dashpotDissipIx,-1,(Attr::hidden|Attr::noSave),"Index for dashpot dissipation (with O.trackEnergy)"))
		((Real,creep_viscosity,1,,"creep viscosity [Pa.s/m]."))
		((Real,etaN,0,,"normal dashpot coefficient of intact bonds (force per relative normal velocity)"))
		((Real,etaT,0,,"tangential dashpot coefficient of intact bonds (force per relative tangential velocity at the contact point, spins included)"))
		((bool,totalForceCriterion,false,,"if true, intact fragile bonds break on Eq. 3 tested on spring + dashpot, -Fn/Fn0 + |Ft|/Ft0 >= 1 (Fn > 0 compression, Fn0 = normalAdhesion, Ft0 = shearAdhesion); the spring is then neither capped nor broken on its own, and a bond meeting the criterion carries its force in that step, is flagged broken (SetBreakingState) and its interaction erased (returns false). If false, the stock tests on the spring force."))
		,,
		.def("normElastEnergy",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::normElastEnergy,"Compute normal elastic energy.")
		.def("shearElastEnergy",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::shearElastEnergy,"Compute shear elastic energy.")
		.def("bendingElastEnergy",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::bendingElastEnergy,"Compute bending elastic energy.")
		.def("twistElastEnergy",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::twistElastEnergy,"Compute twist elastic energy.")
		.def("elasticEnergy",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::totalElastEnergy,"Compute total elastic energy.")
		.def("plasticDissipation",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getPlasticDissipation,"Total energy dissipated in plastic slips (traceEnergy).")
		.def("initPlasticDissipation",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::initPlasticDissipation,"Initialize cummulated plastic dissipation to a value (0 by default).")
		.def("dashpotDissipation",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getDashpotDissipation,"Cumulative energy dissipated by the bond dashpots, sum of -F_d.v dt (>= 0), always computed.")
		.def("initDashpotDissipation",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::initDashpotDissipation,"Set the cumulative dashpot dissipation (0 by default).")
		.def("dashpotStress",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getDashpotStress,"Sum over intact bonds of (x1 - x2) (x) F_d_on_1 of the last step the law ran (Matrix3, compression positive; divide by the cell volume/area for a stress). Zero if the law added nothing in the last step.")
		.def("dashpotPower",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getDashpotPower,"Sum over intact bonds of F_d . v of the last step (<= 0).")
		.def("dashpotCount",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getDashpotCount,"Number of bonds given a dashpot in the last step.")
		.def("totalBreaks",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getTotalBreaks,"Bonds broken so far by the totalForceCriterion test.")
		.def("dashpotIter",&Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getDashpotIter,"Iteration the per-step sums (dashpotStress, dashpotPower, dashpotCount) belong to (-1: none yet).")
	);
	// clang-format on
	FUNCTOR2D(ScGeom6D, CohFrictPhys);
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(Law2_ScGeom6D_CohFrictPhys_DashpotCohesion);

class Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot : public LawFunctor {
public:
	OpenMPAccumulator<Real> plasticDissipation;
	OpenMPAccumulator<Real> dashpotDissipation;
	DashpotStepSums         stepSums;
	long                    sceneIter() const;
	Real                    getPlasticDissipation() const { return (Real)plasticDissipation; }
	void                    initPlasticDissipation(Real initVal = 0)
	{
		plasticDissipation.reset();
		plasticDissipation += initVal;
	}
	Real getDashpotDissipation() const { return (Real)dashpotDissipation; }
	void initDashpotDissipation(Real initVal = 0)
	{
		dashpotDissipation.reset();
		dashpotDissipation += initVal;
	}
	Matrix3r getDashpotStress() const { return stepSums.stress(sceneIter()); }
	Real     getDashpotPower() const { return stepSums.power(sceneIter()); }
	long     getDashpotCapped() const { return stepSums.capped(sceneIter()); }
	long     getDashpotCount() const { return stepSums.count(sceneIter()); }
	long     getDashpotIter() const { return stepSums.lastIter(); }
	Real     elasticEnergy();
	bool     go(shared_ptr<IGeom>&, shared_ptr<IPhys>&, Interaction*) override;
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot,LawFunctor,"Copy of :yref:`Law2_ScGeom_FrictViscoPhys_CundallStrackVisco` (2023.02a) adding the tangential dashpot $-\\eta_t v_t$ to the applied force, the total tangential force (spring + dashpot) capped at $\\tan\\phi |F_n|$ (F_n = phys.normalForce, spring + normal dashpot); phys.shearForce stays the stock spring. Optional out-of-tree plugin (libdashpotlaw.so).",
		((bool,neverErase,false,,"Keep interactions even if particles go away from each other"))
		((bool,sphericalBodies,true,,"If true, compute branch vectors from radii (faster), else use contactPoint-position."))
		((bool,traceEnergy,false,,"Define the total energy dissipated in plastic slips at all contacts."))
		((int,plastDissipIx,-1,(Attr::hidden|Attr::noSave),"Index for plastic dissipation (with O.trackEnergy)"))
		((int,elastPotentialIx,-1,(Attr::hidden|Attr::noSave),"Index for elastic potential energy (with O.trackEnergy)"))
		((int,dashpotDissipIx,-1,(Attr::hidden|Attr::noSave),"Index for dashpot dissipation (with O.trackEnergy)"))
		((Real,etaT,0,,"tangential dashpot coefficient"))
		,,
		.def("elasticEnergy",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::elasticEnergy,"Compute and return the total elastic energy in all \"FrictViscoPhys\" contacts")
		.def("plasticDissipation",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::getPlasticDissipation,"Total energy dissipated in plastic slips (traceEnergy).")
		.def("initPlasticDissipation",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::initPlasticDissipation,"Initialize cummulated plastic dissipation to a value (0 by default).")
		.def("dashpotDissipation",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::getDashpotDissipation,"Cumulative energy dissipated by the added tangential dashpot (after the cap), sum of -F_d.v dt.")
		.def("initDashpotDissipation",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::initDashpotDissipation,"Set the cumulative dashpot dissipation (0 by default).")
		.def("dashpotStress",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::getDashpotStress,"Sum over contacts of (x1 - x2) (x) F_d_on_1 of the added tangential force, last step (Matrix3).")
		.def("dashpotPower",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::getDashpotPower,"Sum over contacts of F_d . v of the last step.")
		.def("dashpotCapped",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::getDashpotCapped,"Contacts whose spring + dashpot was capped at tan(phi)|Fn| in the last step.")
		.def("dashpotCount",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::getDashpotCount,"Contacts given a dashpot in the last step.")
		.def("dashpotIter",&Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::getDashpotIter,"Iteration the per-step sums belong to (-1: none yet).")
	);
	// clang-format on
	FUNCTOR2D(ScGeom, FrictViscoPhys);
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot);

} // namespace yade
