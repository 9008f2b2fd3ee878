#include "slung/io/contract.hpp"

#include <cmath>
#include <filesystem>
#include <vector>

#include "slung/io/run.hpp"
#include "slung/scenario/scenario.hpp"

namespace slung::io {

namespace {

// The commanded force and thrust limit of vehicle k.
Vec3 commanded(const SingleLiftPlant& p, int) {
  return p.state().F_cmd;
}
Vec3 commanded(const MultibodyPlant& p, int k) {
  return p.state().F_cmd[static_cast<std::size_t>(k)];
}
Vec3 commanded(const RecoveryPlant& p, int k) {
  return p.state().F_cmd[static_cast<std::size_t>(k)];
}
double thrust_max(const SingleLiftPlant& p, int) {
  return p.model().uav.thrust_max;
}
double thrust_max(const MultibodyPlant& p, int k) {
  return p.model().uavs[static_cast<std::size_t>(k)].params.thrust_max;
}
double thrust_max(const RecoveryPlant& p, int k) {
  return p.model().uavs[static_cast<std::size_t>(k)].params.thrust_max;
}

struct Flight {
  std::string error;
  bool finite = true;
  double force_ratio = 0.0, excursion = 0.0;
  double load_below = std::numeric_limits<double>::infinity();
  std::vector<double> log;  // every logged row, for the determinism check
  long allocations = -1;
};

// Flies the model for `duration` s, logging at the scenario's rate into preallocated rows.
template <class Sim>
Flight fly(const typename Sim::Model& model, double duration,
           const std::function<long()>& allocations) {
  Flight f;
  Sim sim(model, 1);
  const std::size_t n_cols = sim.columns().size();
  const long steps = std::min(sim.total_steps(), std::lround(duration / sim.plant().dt()));
  const long n_rows = steps / sim.plant().dividers().log_every + 2;
  f.log.assign(static_cast<std::size_t>(n_rows) * n_cols, 0.0);
  std::vector<Vec3> start(static_cast<std::size_t>(sim.vehicles()));
  TeamTruth tt;
  sim.plant().team_truth(tt);
  for (int k = 0; k < sim.vehicles(); ++k) start[static_cast<std::size_t>(k)] = tt.p[k];
  std::size_t row = 0;
  const long before = allocations ? allocations() : 0;
  for (long i = 0; i < steps; ++i) {
    if (sim.log_due() && row < static_cast<std::size_t>(n_rows)) {
      double* r = f.log.data() + row * n_cols;
      sim.log_row(r);
      for (std::size_t c = 0; c < n_cols; ++c) f.finite = f.finite && std::isfinite(r[c]);
      ++row;
    }
    if (auto err = sim.step()) {
      f.error = *err;
      break;
    }
    sim.plant().team_truth(tt);
    for (int k = 0; k < sim.vehicles(); ++k) {
      const Vec3 F = commanded(sim.plant(), k);
      f.finite = f.finite && F.allFinite();
      f.force_ratio = std::max(f.force_ratio, F.norm() / thrust_max(sim.plant(), k));
      f.excursion = std::max(f.excursion, (tt.p[k] - start[static_cast<std::size_t>(k)]).norm());
      if (tt.has_load) f.load_below = std::min(f.load_below, tt.load_p.z() - tt.p[k].z());
    }
  }
  if (allocations) f.allocations = allocations() - before;
  f.log.resize(row * n_cols);
  return f;
}

Flight fly_scenario(const scenario::Scenario& sc, double duration,
                    const std::function<long()>& allocations) {
  if (sc.family == "recovery") return fly<RecoverySim>(sc.recovery, duration, allocations);
  if (sc.family == "multibody") return fly<MultibodySim>(sc.multibody, duration, allocations);
  return fly<SingleLiftSim>(sc.single_lift, duration, allocations);
}

bool same_log(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i]) && !(std::isnan(a[i]) && std::isnan(b[i]))) return false;
  return true;
}

}  // namespace

std::vector<scenario::ContractCase> contract_cases(const scenario::ControllerType& t) {
  if (!t.contract.empty()) return t.contract;
  std::vector<scenario::ContractCase> out;
  for (const std::string& f : t.families) {
    const std::string s =
        f == "recovery" ? std::string("ch8_recovery") : "contract/" + f + "_hover";
    out.push_back({s, {"controller.type=" + t.name}});
  }
  return out;
}

ContractReport run_contract(const std::string& type, const scenario::ContractCase& c,
                            double duration, const std::function<long()>& allocations) {
  ContractReport r;
  r.type = type;
  r.scenario = c.scenario;
  scenario::Scenario sc = scenario::load_scenario(resolve_scenario(c.scenario), c.set, 1);
  r.family = sc.family;
  const Flight a = fly_scenario(sc, duration, allocations);
  r.error = a.error;
  r.finite = a.finite;
  r.max_force_ratio = a.force_ratio;
  r.max_excursion = a.excursion;
  r.min_load_below = a.load_below;
  r.allocations = a.allocations;
  r.duration = duration;
  const Flight b = fly_scenario(sc, duration, {});
  r.deterministic = a.error == b.error && same_log(a.log, b.log);
  // Lost neighbours: every radio link down for 1 s from the middle of the flight.
  const LinkOutage down{0.4 * duration, 0.4 * duration + 1.0};
  std::vector<LinkParams>* links = nullptr;
  if (sc.family == "multibody" && sc.multibody.uavs.size() > 1) links = &sc.multibody.links.links;
  if (sc.family == "recovery") links = &sc.recovery.network.links;
  if (links) {
    for (LinkParams& lp : *links) lp.outages.push_back(down);
    const Flight o = fly_scenario(sc, duration, {});
    r.outage_run = true;
    r.outage_error = o.error;
    r.outage_finite = o.finite;
    r.outage_max_excursion = o.excursion;
  }
  return r;
}

}  // namespace slung::io
