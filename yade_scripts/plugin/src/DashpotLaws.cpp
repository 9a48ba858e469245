// See DashpotLaws.hpp. The go() bodies are the 2023.02a stock code (CohesiveFrictionalContactLaw.cpp,
// FrictViscoPM.cpp) with the dashpot blocks marked "DASHPOT"; everything else is unchanged, so that
// with etaN = etaT = 0 (and totalForceCriterion false) the stock arithmetic runs bit for bit.
#include "DashpotLaws.hpp"
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <pkg/dem/ScGeom.hpp>
#include <algorithm>

namespace yade {

using math::max;
using math::min;

YADE_PLUGIN((Law2_ScGeom6D_CohFrictPhys_DashpotCohesion)(Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot));
CREATE_LOGGER(Law2_ScGeom6D_CohFrictPhys_DashpotCohesion);
CREATE_LOGGER(Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot);

/********************** DashpotStepSums ****************************/

DashpotStepSums::DashpotStepSums()
{
#ifdef YADE_OPENMP
	slots.resize(std::max({ omp_get_max_threads(), omp_get_num_procs(), 1 }));
#else
	slots.resize(1);
#endif
}

long DashpotStepSums::lastIter() const
{
	long it = -1;
	for (const auto& s : slots)
		it = std::max(it, s.iter);
	return it;
}

#define DASHPOT_SUM(TYPE, FIELD, ZERO)                                                                                                               \
	long it = lastIter();                                                                                                                        \
	TYPE ret(ZERO);                                                                                                                              \
	if (it < 0 || it < sceneIter - 1) return ret;                                                                                                \
	for (const auto& s : slots)                                                                                                                  \
		if (s.iter == it) ret += s.FIELD;                                                                                                    \
	return ret;

Matrix3r DashpotStepSums::stress(long sceneIter) const { DASHPOT_SUM(Matrix3r, stress, Matrix3r::Zero()) }
Real     DashpotStepSums::power(long sceneIter) const { DASHPOT_SUM(Real, power, 0) }
long     DashpotStepSums::capped(long sceneIter) const { DASHPOT_SUM(long, capped, 0) }
long     DashpotStepSums::count(long sceneIter) const { DASHPOT_SUM(long, count, 0) }
#undef DASHPOT_SUM

static long currentSceneIter()
{
	const auto& s = Omega::instance().getScene();
	return s ? s->iter : 0;
}
long Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::sceneIter() const { return currentSceneIter(); }
long Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::sceneIter() const { return currentSceneIter(); }

/********************** Law2_ScGeom6D_CohFrictPhys_DashpotCohesion ****************************/

Real Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::getPlasticDissipation() const { return (Real)plasticDissipation; }
void Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::initPlasticDissipation(Real initVal)
{
	plasticDissipation.reset();
	plasticDissipation += initVal;
}

Real Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::normElastEnergy()
{
	Real normEnergy = 0;
	FOREACH(const shared_ptr<Interaction>& I, *scene->interactions)
	{
		if (!I->isReal()) continue;
		CohFrictPhys* phys = YADE_CAST<CohFrictPhys*>(I->phys.get());
		if (phys) { normEnergy += 0.5 * (phys->normalForce.squaredNorm() / phys->kn); }
	}
	return normEnergy;
}
Real Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::shearElastEnergy()
{
	Real shearEnergy = 0;
	FOREACH(const shared_ptr<Interaction>& I, *scene->interactions)
	{
		if (!I->isReal()) continue;
		CohFrictPhys* phys = YADE_CAST<CohFrictPhys*>(I->phys.get());
		if (phys) { shearEnergy += 0.5 * (phys->shearForce.squaredNorm() / phys->ks); }
	}
	return shearEnergy;
}
Real Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::bendingElastEnergy()
{
	Real bendingEnergy = 0;
	FOREACH(const shared_ptr<Interaction>& I, *scene->interactions)
	{
		if (!I->isReal()) continue;
		CohFrictPhys* phys = YADE_CAST<CohFrictPhys*>(I->phys.get());
		if (phys) { bendingEnergy += 0.5 * (phys->moment_bending.squaredNorm() / phys->kr); }
	}
	return bendingEnergy;
}
Real Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::twistElastEnergy()
{
	Real twistEnergy = 0;
	FOREACH(const shared_ptr<Interaction>& I, *scene->interactions)
	{
		if (!I->isReal()) continue;
		CohFrictPhys* phys = YADE_CAST<CohFrictPhys*>(I->phys.get());
		if (phys) { twistEnergy += 0.5 * (phys->moment_twist.squaredNorm() / phys->ktw); }
	}
	return twistEnergy;
}
Real Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::totalElastEnergy()
{
	Real totalEnergy = 0;
	FOREACH(const shared_ptr<Interaction>& I, *scene->interactions)
	{
		if (!I->isReal()) continue;
		CohFrictPhys* phys = YADE_CAST<CohFrictPhys*>(I->phys.get());
		if (phys) {
			totalEnergy += 0.5 * (phys->normalForce.squaredNorm() / phys->kn);
			totalEnergy += 0.5 * (phys->shearForce.squaredNorm() / phys->ks);
			totalEnergy += 0.5 * (phys->moment_bending.squaredNorm() / phys->kr);
			totalEnergy += 0.5 * (phys->moment_twist.squaredNorm() / phys->ktw);
		}
	}
	return totalEnergy;
}

bool Law2_ScGeom6D_CohFrictPhys_DashpotCohesion::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* contact)
{
	const Real&   dt              = scene->dt;
	const int&    id1             = contact->getId1();
	const int&    id2             = contact->getId2();
	ScGeom6D*     geom            = YADE_CAST<ScGeom6D*>(ig.get());
	CohFrictPhys* phys            = YADE_CAST<CohFrictPhys*>(ip.get());
	Vector3r&     shearForceFirst = phys->shearForce;

	// DASHPOT: which path this interaction takes
	// Eq. 3 on the totals replaces the stock spring tests (tension break, shear cap) on intact fragile bonds
	const bool totalTest = !phys->cohesionBroken && totalForceCriterion && phys->fragile;

	if (contact->isFresh(scene)) shearForceFirst = Vector3r::Zero();
	Real un = geom->penetrationDepth;
	Real Fn = phys->kn * (un - phys->unp);

	if (!totalTest && phys->fragile && (-Fn) > phys->normalAdhesion) {
		// BREAK due to tension
		return false;
	} else {
		if (!totalTest && (-Fn) > phys->normalAdhesion) { //normal plasticity
			Fn        = -phys->normalAdhesion;
			phys->unp = un + phys->normalAdhesion / phys->kn;
			if (phys->unpMax >= 0 && -phys->unp > phys->unpMax) return false;
		}
		phys->normalForce = Fn * geom->normal;
		State* de1        = Body::byId(id1, scene)->state.get();
		State* de2        = Body::byId(id2, scene)->state.get();
		///////////////////////// CREEP START ///////////
		if (shear_creep) shearForceFirst -= phys->ks * (shearForceFirst * dt / creep_viscosity);
		///////////////////////// CREEP END ////////////

		Vector3r&       shearForce = geom->rotate(phys->shearForce);
		const Vector3r& dus        = geom->shearIncrement();

		//Linear elasticity giving "trial" shear force
		shearForce -= phys->ks * dus;

		Real Fs    = phys->shearForce.norm();
		Real maxFs = phys->shearAdhesion;
		if (!phys->cohesionDisablesFriction || maxFs == 0) maxFs += Fn * phys->tangensOfFrictionAngle;
		maxFs = math::max((Real)0, maxFs);
		if (!totalTest && Fs > maxFs) { //Plasticity condition on shear force
			if (phys->fragile && !phys->cohesionBroken) {
				phys->SetBreakingState();
				maxFs = max((Real)0, Fn * phys->tangensOfFrictionAngle);
			}
			maxFs               = maxFs / Fs;
			Vector3r trialForce = shearForce;
			shearForce *= maxFs;
			if (scene->trackEnergy || traceEnergy) {
				Real sheardissip = ((1 / phys->ks) * (trialForce - shearForce)) /*plastic disp*/.dot(shearForce) /*active force*/;
				if (sheardissip > 0) {
					plasticDissipation += sheardissip;
					if (scene->trackEnergy) scene->energy->add(sheardissip, "shearDissip", shearDissipIx, /*reset*/ false);
				}
			}
			if (Fn < 0) phys->normalForce = Vector3r::Zero(); //Vector3r::Zero()
		}
		const Vector3r shift2 = scene->isPeriodic ? scene->cell->intrShiftPos(contact->cellDist) : Vector3r::Zero();
		bool           brokenByTotal = false;
		// DASHPOT on bonds intact after this step's stock tests: a bond broken in shear in this step applies
		// the stock (capped, frictional) force only, as one broken in tension applies nothing
		const bool withDashpot = !phys->cohesionBroken && (etaN != 0 || etaT != 0);
		if (!withDashpot && !totalTest) {
			//Apply the force (stock)
			applyForceAtContactPoint(-phys->normalForce - shearForce, geom->contactPoint, id1, de1->se3.position, id2, de2->se3.position + shift2);
		} else {
			// DASHPOT: F_d on body 2, from the relative velocity of 2's contact point to 1's (exact branches, image velocity)
			const Vector3r  shiftVel = scene->isPeriodic ? scene->cell->intrShiftVel(contact->cellDist) : Vector3r::Zero();
			const Vector3r  v        = geom->getIncidentVel(de1, de2, dt, shift2, shiftVel, /*avoidGranularRatcheting*/ false);
			const Vector3r& n        = geom->normal;
			const Real      vn       = n.dot(v);
			const Vector3r  vt       = v - vn * n;
			const Real      FdN      = -etaN * vn; // > 0 compression, as Fn
			const Vector3r  FdT      = -etaT * vt;
			const Vector3r  Fd       = FdN * n + FdT;
			if (totalTest) {
				// Eq. 3 on spring + dashpot: -Fn/Fn0 + |Ft|/Ft0 >= 1
				const Real FnTot = Fn + FdN;
				const Real FtTot = (shearForce + FdT).norm();
				if (-FnTot / phys->normalAdhesion + FtTot / phys->shearAdhesion >= 1) {
					phys->SetBreakingState();
					brokenByTotal = true;
					totalBreaks += 1;
				}
			}
			applyForceAtContactPoint(
			        -phys->normalForce - shearForce - Fd, geom->contactPoint, id1, de1->se3.position, id2, de2->se3.position + shift2);
			const Real power = Fd.dot(v);
			auto&      sums  = stepSums.here(scene->iter);
			sums.stress += (de2->se3.position + shift2 - de1->se3.position) * Fd.transpose();
			sums.power += power;
			sums.count += 1;
			dashpotDissipation += -power * dt;
			if (scene->trackEnergy) scene->energy->add(-power * dt, "dashpotDissip", dashpotDissipIx, /*reset*/ false);
		}

		/// Moment law  ///
		if (phys->momentRotationLaw && (!phys->cohesionBroken || always_use_moment_law)) {
			if (!useIncrementalForm) {
				if (twist_creep) {
					Real        viscosity_twist     = creep_viscosity * math::pow((2 * math::min(geom->radius1, geom->radius2)), 2) / 16.0;
					Real        angle_twist_creeped = geom->getTwist() * (1 - dt / viscosity_twist);
					Quaternionr q_twist(AngleAxisr(geom->getTwist(), geom->normal));
					Quaternionr q_twist_creeped(AngleAxisr(angle_twist_creeped, geom->normal));
					Quaternionr q_twist_delta(q_twist_creeped * q_twist.conjugate());
					geom->twistCreep = geom->twistCreep * q_twist_delta;
				}
				phys->moment_twist   = (geom->getTwist() * phys->ktw) * geom->normal;
				phys->moment_bending = geom->getBending() * phys->kr;
			} else {
				if (twist_creep)
					throw std::invalid_argument("Law2_ScGeom6D_CohFrictPhys_DashpotCohesion: no twis creep is included if the incremental "
					                            "form for the rotations is used.");
				Vector3r relAngVel = geom->getRelAngVel(de1, de2, dt);
				// *** Bending ***//
				Vector3r relAngVelBend = relAngVel - geom->normal.dot(relAngVel) * geom->normal;
				Vector3r relRotBend    = relAngVelBend * dt;
				Vector3r& momentBend   = phys->moment_bending;
				momentBend             = geom->rotate(momentBend);
				momentBend             = momentBend - phys->kr * relRotBend;
				// *** Torsion ***//
				Vector3r relAngVelTwist = geom->normal.dot(relAngVel) * geom->normal;
				Vector3r relRotTwist    = relAngVelTwist * dt;
				Vector3r& momentTwist   = phys->moment_twist;
				momentTwist             = geom->rotate(momentTwist);
				momentTwist             = momentTwist - phys->ktw * relRotTwist;
			}
			/// Plasticity ///
			if (phys->maxRollPl >= 0.) {
				Real RollMax = phys->maxRollPl * phys->normalForce.norm();
				if (!useIncrementalForm)
					LOG_WARN("If useIncrementalForm is false, then plasticity will not be applied correctly (the total formulation would not "
					         "reproduce irreversibility).");
				Real scalarRoll = phys->moment_bending.norm();
				if (scalarRoll > RollMax) {
					Real ratio = RollMax / scalarRoll;
					phys->moment_bending *= ratio;
					if (scene->trackEnergy) {
						Real bendingdissip = ((1 / phys->kr) * (scalarRoll - RollMax) * RollMax);
						if (bendingdissip > 0) scene->energy->add(bendingdissip, "bendingDissip", bendingDissipIx, /*reset*/ false);
					}
				}
			}
			if (phys->maxTwistPl >= 0.) {
				Real TwistMax = phys->maxTwistPl * phys->normalForce.norm();
				if (!useIncrementalForm)
					LOG_WARN("If useIncrementalForm is false, then plasticity will not be applied correctly (the total formulation would not "
					         "reproduce irreversibility).");
				Real scalarTwist = phys->moment_twist.norm();
				if (scalarTwist > TwistMax) {
					Real ratio = TwistMax / scalarTwist;
					phys->moment_twist *= ratio;
					if (scene->trackEnergy) {
						Real twistdissip = ((1 / phys->ktw) * (scalarTwist - TwistMax) * TwistMax);
						if (twistdissip > 0) scene->energy->add(twistdissip, "twistDissip", twistDissipIx, /*reset*/ false);
					}
				}
			}
			Vector3r moment = phys->moment_twist + phys->moment_bending;
			scene->forces.addTorque(id1, -moment);
			scene->forces.addTorque(id2, moment);
		}
		/// Moment law END       ///
		// DASHPOT: a bond broken by Eq. 3 on the totals carried its force in this step; its interaction is erased now
		// (reset by the InteractionLoop), so that a pair still touching comes back as an ordinary contact.
		if (brokenByTotal) return false;
	}
	return true;
}

/********************** Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot ****************************/

Real Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::elasticEnergy()
{
	Real energy = 0;
	FOREACH(const shared_ptr<Interaction>& I, *scene->interactions)
	{
		if (!I->isReal()) continue;
		FrictPhys* phys = dynamic_cast<FrictPhys*>(I->phys.get());
		if (phys) { energy += 0.5 * (phys->normalForce.squaredNorm() / phys->kn + phys->shearForce.squaredNorm() / phys->ks); }
	}
	return energy;
}

bool Law2_ScGeom_FrictViscoPhys_CundallStrackViscoDashpot::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* contact)
{
	int id1 = contact->getId1(), id2 = contact->getId2();

	ScGeom*         geom = static_cast<ScGeom*>(ig.get());
	FrictViscoPhys* phys = static_cast<FrictViscoPhys*>(ip.get());
	if (geom->penetrationDepth < 0) {
		if (neverErase) {
			phys->shearForce  = Vector3r::Zero();
			phys->normalForce = Vector3r::Zero();
		} else
			return false;
	}
	Real& un          = geom->penetrationDepth;
	phys->normalForce = phys->kn * math::max(un, (Real)0) * geom->normal;

	/* DAMPING CONTRIBUTION (stock normal dashpot) */
	const Vector3r shift2   = scene->isPeriodic ? scene->cell->intrShiftPos(contact->cellDist) : Vector3r::Zero();
	const Vector3r shiftVel = scene->isPeriodic ? scene->cell->intrShiftVel(contact->cellDist) : Vector3r::Zero();

	State* de1 = Body::byId(id1, scene)->state.get();
	State* de2 = Body::byId(id2, scene)->state.get();

	Vector3r incidentV  = geom->getIncidentVel(de1, de2, scene->dt, shift2, shiftVel); // stock: avoidGranularRatcheting = true
	Vector3r incidentVn = geom->normal.dot(incidentV) * geom->normal;
	phys->normalViscous = phys->cn * incidentVn;
	phys->normalForce -= phys->normalViscous;

	// shear force
	Vector3r&       shearForce = geom->rotate(phys->shearForce);
	const Vector3r& shearDisp  = geom->shearIncrement();
	shearForce -= phys->ks * shearDisp;
	Real maxFs = phys->normalForce.squaredNorm() * math::pow(phys->tangensOfFrictionAngle, 2);

	if (!scene->trackEnergy && !traceEnergy) {
		if (shearForce.squaredNorm() > maxFs) {
			Real ratio = sqrt(maxFs) / shearForce.norm();
			shearForce *= ratio;
		}
	} else {
		if (shearForce.squaredNorm() > maxFs) {
			Real     ratio      = sqrt(maxFs) / shearForce.norm();
			Vector3r trialForce = shearForce;
			shearForce *= ratio;
			Real dissip = ((1 / phys->ks) * (trialForce - shearForce)).dot(shearForce);
			if (traceEnergy) plasticDissipation += dissip;
			else if (dissip > 0)
				scene->energy->add(dissip, "plastDissip", plastDissipIx, /*reset*/ false);
		}
		scene->energy->add(
		        0.5 * (phys->normalForce.squaredNorm() / phys->kn + phys->shearForce.squaredNorm() / phys->ks),
		        "elastPotential",
		        elastPotentialIx,
		        /*reset at every timestep*/ true);
	}
	Vector3r force = -phys->normalForce - shearForce;
	if (etaT != 0) {
		// DASHPOT: tangential -etaT v_t (exact branches), spring + dashpot capped at tan(phi)|Fn|; the spring is left as it is
		const Vector3r v     = geom->getIncidentVel(de1, de2, scene->dt, shift2, shiftVel, /*avoidGranularRatcheting*/ false);
		const Vector3r vt    = v - geom->normal.dot(v) * geom->normal;
		Vector3r       d     = -etaT * vt; // on body 2
		const Vector3r trial = shearForce + d;
		const Real     t2    = trial.squaredNorm();
		auto&          sums  = stepSums.here(scene->iter);
		if (t2 > maxFs) {
			d = trial * (sqrt(maxFs) / sqrt(t2)) - shearForce;
			sums.capped += 1;
		}
		force -= d;
		const Real power = d.dot(v);
		sums.stress += (de2->se3.position + shift2 - de1->se3.position) * d.transpose();
		sums.power += power;
		sums.count += 1;
		dashpotDissipation += -power * scene->dt;
		if (scene->trackEnergy) scene->energy->add(-power * scene->dt, "dashpotDissip", dashpotDissipIx, /*reset*/ false);
	}
	if (!scene->isPeriodic && !sphericalBodies) {
		applyForceAtContactPoint(force, geom->contactPoint, id1, de1->se3.position, id2, de2->se3.position);
	} else {
		scene->forces.addForce(id1, force);
		scene->forces.addForce(id2, -force);
		scene->forces.addTorque(id1, (geom->radius1 - 0.5 * geom->penetrationDepth) * geom->normal.cross(force));
		scene->forces.addTorque(id2, (geom->radius2 - 0.5 * geom->penetrationDepth) * geom->normal.cross(force));
	}
	return true;
}

} // namespace yade
