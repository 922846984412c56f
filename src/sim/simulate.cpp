#include "quadmc/sim/simulate.hpp"

#include <exception>

#include "quadmc/sim/attitude_loop.hpp"
#include "quadmc/sim/integrator3_loop.hpp"
#include "quadmc/sim/quadrotor_loop.hpp"
#include "quadmc/sim/smc2_loop.hpp"

namespace quadmc {

namespace {

template <TranslationalLaw TL>
SimulationResult dispatch_quadrotor(const Scenario& sc, AttitudeLaw a, Trace* trace) {
  switch (a) {
    case AttitudeLaw::kBs:
      return run_quadrotor<TL, AttitudeLaw::kBs>(sc, trace);
    case AttitudeLaw::kAbs:
      return run_quadrotor<TL, AttitudeLaw::kAbs>(sc, trace);
    case AttitudeLaw::kSbs:
      return run_quadrotor<TL, AttitudeLaw::kSbs>(sc, trace);
    case AttitudeLaw::kAsbs1:
      return run_quadrotor<TL, AttitudeLaw::kAsbs1>(sc, trace);
    case AttitudeLaw::kAsbs2:
      return run_quadrotor<TL, AttitudeLaw::kAsbs2>(sc, trace);
  }
  throw std::logic_error("unhandled attitude law");
}

SimulationResult dispatch_attitude(const Scenario& sc, AttitudeLaw a, Trace* trace) {
  switch (a) {
    case AttitudeLaw::kBs:
      return run_attitude<AttitudeLaw::kBs>(sc, trace);
    case AttitudeLaw::kAbs:
      return run_attitude<AttitudeLaw::kAbs>(sc, trace);
    case AttitudeLaw::kSbs:
      return run_attitude<AttitudeLaw::kSbs>(sc, trace);
    case AttitudeLaw::kAsbs1:
      return run_attitude<AttitudeLaw::kAsbs1>(sc, trace);
    case AttitudeLaw::kAsbs2:
      return run_attitude<AttitudeLaw::kAsbs2>(sc, trace);
  }
  throw std::logic_error("unhandled attitude law");
}

SimulationResult dispatch_smc2(const Scenario& sc, SmcLaw l, Trace* trace) {
  switch (l) {
    case SmcLaw::kSmc:
      return run_smc2<SmcLaw::kSmc>(sc, trace);
    case SmcLaw::kAsmc1:
      return run_smc2<SmcLaw::kAsmc1>(sc, trace);
    case SmcLaw::kAsmc2:
      return run_smc2<SmcLaw::kAsmc2>(sc, trace);
    case SmcLaw::kSbs1:
      return run_smc2<SmcLaw::kSbs1>(sc, trace);
    case SmcLaw::kSbs2:
      return run_smc2<SmcLaw::kSbs2>(sc, trace);
  }
  throw std::logic_error("unhandled smc law");
}

SimulationResult dispatch(const Scenario& sc, const Variant& v, Trace* trace) {
  if (v.plant != sc.plant)
    throw std::logic_error("variant plant differs from scenario plant");
  switch (sc.plant) {
    case PlantKind::kQuadrotor:
      return v.translational == TranslationalLaw::kTeel
                 ? dispatch_quadrotor<TranslationalLaw::kTeel>(sc, v.attitude, trace)
                 : dispatch_quadrotor<TranslationalLaw::kRobustTeel>(sc, v.attitude,
                                                                     trace);
    case PlantKind::kIntegrator3:
      return v.translational == TranslationalLaw::kTeel
                 ? run_integrator3<TranslationalLaw::kTeel>(sc, trace)
                 : run_integrator3<TranslationalLaw::kRobustTeel>(sc, trace);
    case PlantKind::kAttitude:
      return dispatch_attitude(sc, v.attitude, trace);
    case PlantKind::kSmc2:
      return dispatch_smc2(sc, v.smc, trace);
  }
  throw std::logic_error("unhandled plant");
}

}  // namespace

SimulationResult simulate(const Scenario& sc, const Variant& v, Trace* trace) {
  try {
    return dispatch(sc, v, trace);
  } catch (const std::exception& e) {
    SimulationResult r;
    r.status = Status::kError;
    r.message = e.what();
    r.metrics.fill(NAN);
    return r;
  } catch (...) {
    SimulationResult r;
    r.status = Status::kError;
    r.message = "unknown exception";
    r.metrics.fill(NAN);
    return r;
  }
}

bool metric_applies(PlantKind p, Metric m) {
  switch (p) {
    case PlantKind::kQuadrotor:
      return true;
    case PlantKind::kIntegrator3:
      return m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax ||
             m == Metric::kSettleTime || m == Metric::kTorqueMax ||
             m == Metric::kEffortL2 || m == Metric::kTorqueTv ||
             m == Metric::kNuSatFraction || m == Metric::kFailTime;
    case PlantKind::kSmc2:
      return m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax ||
             m == Metric::kSettleTime || m == Metric::kTorqueMax ||
             m == Metric::kEffortL2 || m == Metric::kTorqueTv ||
             m == Metric::kGainFinal || m == Metric::kGainMax || m == Metric::kGainMean ||
             m == Metric::kFailTime;
    case PlantKind::kAttitude:
      return m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax ||
             m == Metric::kSettleTime || m == Metric::kYawRms || m == Metric::kAttRms ||
             m == Metric::kTorqueMax || m == Metric::kEffortL2 ||
             m == Metric::kTorqueTv || m == Metric::kGainFinal || m == Metric::kGainMax ||
             m == Metric::kGainMean || m == Metric::kR33Min || m == Metric::kFailTime;
  }
  return false;
}

const char* metric_unit(PlantKind p, Metric m) {
  const bool pos =
      m == Metric::kPosRms || m == Metric::kPosMax || m == Metric::kPosTailMax;
  switch (p) {
    case PlantKind::kQuadrotor:
      return metric_info(m).unit;
    case PlantKind::kAttitude:
      return pos ? "rad" : metric_info(m).unit;
    case PlantKind::kIntegrator3:
    case PlantKind::kSmc2:
      if (pos || m == Metric::kTorqueMax || m == Metric::kGainFinal ||
          m == Metric::kGainMax || m == Metric::kGainMean || m == Metric::kNuSatFraction)
        return "1";
      if (m == Metric::kEffortL2) return "s";
      if (m == Metric::kTorqueTv) return "1/s";
      return metric_info(m).unit;
  }
  return metric_info(m).unit;
}

}  // namespace quadmc
