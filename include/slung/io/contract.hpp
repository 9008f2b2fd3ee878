// The controller contract (RotorPy's habit): what every registered controller must do in the
// world it is made for, measured on one contract case (scenario/controllers.hpp ContractCase):
//  - hold its vehicle(s) and load for `duration` s: every logged value finite, the commanded
//    force within the vehicles' thrust limit, the vehicles near their start and above the load;
//  - be deterministic (two runs give the same log, bit for bit);
//  - allocate nothing in the step loop (counted by the caller's hook, which replaces operator
//    new: tests/test_controller_contract.cpp, and the same in a user's own test);
//  - survive 1 s with every radio link down (lost neighbours) without a non-finite value.
// Used by slung's test suite for every registered type, and by users for their own.
#pragma once

#include <functional>
#include <limits>
#include <string>

#include "slung/scenario/controllers.hpp"

namespace slung::io {

struct ContractReport {
  std::string type, scenario, family;
  std::string error;             // a run that failed (empty when it ran to the end)
  double duration = 0.0;         // s flown
  bool finite = true;            // every logged value and every setpoint finite
  double max_force_ratio = 0.0;  // max |F_cmd| / thrust_max over vehicles and steps
  double max_excursion = 0.0;    // m, the farthest any vehicle got from its start
  double min_load_below = std::numeric_limits<double>::infinity();  // m, min z_load - z_vehicle
  bool deterministic = false;  // the second run's log equals the first's
  long allocations = -1;       // operator new calls in the step loop (-1: not counted)
  bool outage_run = false;     // the world has a radio and the outage run was made
  std::string outage_error;    // the outage run's failure, if any
  bool outage_finite = true;
  double outage_max_excursion = 0.0;  // m
};

// Flies `type` on case c for `duration` s (the case's scenario, its --set overrides, seed 1).
// allocations: a counter of operator new calls (may be empty). Throws ScenarioError on a bad
// case.
ContractReport run_contract(const std::string& type, const scenario::ContractCase& c,
                            double duration, const std::function<long()>& allocations);

// The cases of a registered type: its own, or the family's hover case with controller.type set
// (share/slung/contract/<family>_hover.yaml; the recovery family: ch8_recovery).
std::vector<scenario::ContractCase> contract_cases(const scenario::ControllerType& t);

}  // namespace slung::io
