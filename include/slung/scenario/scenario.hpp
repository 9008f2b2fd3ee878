// Scenario files -> the plain model structs of slung_core. See docs/scenarios.md for the keys.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "slung/scenario/reader.hpp"
#include "slung/scenario/sanity.hpp"
#include "slung/world/multibody_sim.hpp"
#include "slung/world/recovery_sim.hpp"
#include "slung/world/single_lift_sim.hpp"

namespace slung::scenario {

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  std::string family;  // "single_lift", "multibody" or "recovery"
  std::uint64_t seed = 1;
  SingleLiftModel single_lift;
  MultibodySimModel multibody;
  RecoverySimModel recovery;
  SanityParams sanity;  // run-time bounds (io/sanity.hpp)
  YAML::Node resolved;  // every value used, defaults filled in
};

// Parses and validates a scenario file with --set overrides; throws ScenarioError.
// seed_override >= 0 replaces sim.seed.
Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides,
                       long long seed_override = -1);

// Resolved scenario as YAML text.
std::string resolved_yaml(const Scenario& s);

// The same scenario with another seed (its resolved tree a copy that records it), as
// load_scenario(file, overrides, seed) would give.
Scenario with_seed(const Scenario& s, std::uint64_t seed);

// The family's simulated duration (s) and number of vehicles.
double duration(const Scenario& s);
int vehicle_count(const Scenario& s);
// Each multirotor's thrust limit (N), vehicle k at [k].
std::vector<double> thrust_max(const Scenario& s);

}  // namespace slung::scenario
