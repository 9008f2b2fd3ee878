// The controller registry: controller.type -> a reader that turns the scenario's `controller:`
// section into a ControllerSpec (agent/controller.hpp). slung registers the thesis' controllers;
// code outside slung adds its own with register_controller() (or a static
// ControllerRegistration) before loading a scenario, without editing slung. See
// examples/custom_controller/.
//
// A reader gets the section (Section: number(), required_number(), vec3(), child(), ... with
// FILE:LINE: key errors) and the world it is read for; every key it does not ask for is rejected
// after it returns.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "slung/agent/controller.hpp"
#include "slung/control/controllers.hpp"
#include "slung/control/net_recovery_controller.hpp"
#include "slung/scenario/reader.hpp"

namespace slung {
struct SingleLiftModel;
struct MultibodySimModel;
struct RecoverySimModel;
}  // namespace slung

namespace slung::scenario {

// What a reader may know of the world: its family and model as read so far (bodies, cables,
// initial state, rates: everything but the controller).
struct ControllerWorld {
  std::string family;  // "single_lift", "multibody" or "recovery"
  int vehicles = 1;
  double control_period = 0.01;  // s (controller.period, already read)
  const SingleLiftModel* single_lift = nullptr;
  const MultibodySimModel* multibody = nullptr;
  const RecoverySimModel* recovery = nullptr;
  std::vector<OpenLoopVehicle> scripted;  // multibody: each uav's force / force_sine_* keys
  // recovery: the team's coordinator, supervisor, formation, failsafe and abort settings (the
  // scenario's coordinator/formation/failsafe/abort sections).
  const NetRecoveryParams* recovery_team = nullptr;
};

using ControllerReader =
    std::function<std::shared_ptr<const ControllerSpec>(Section& ctl, const ControllerWorld& w)>;

// A case of the controller contract test (tests/test_controller_contract.cpp): a scenario (a
// bundled name or a path) and --set overrides that select and configure the controller.
struct ContractCase {
  std::string scenario;
  std::vector<std::string> set;
};

struct ControllerType {
  std::string name;                   // the controller.type value
  std::vector<std::string> families;  // the worlds it is made for
  std::string summary;                // one line for `slung controllers`
  ControllerReader read;
  // Where the contract test flies it (empty: the family's hover case with controller.type set).
  std::vector<ContractCase> contract;
};

// Adds a type. Throws std::invalid_argument when the name is already taken in one of its
// families, or when it has no reader or no family.
void register_controller(ControllerType type);

// Every registered type, the thesis' first, then the others in registration order.
std::vector<ControllerType> controller_types();
std::vector<std::string> controller_names(const std::string& family);

// Reads `type` (default def) and the rest of the section with the registered reader; an
// unknown type fails at key 'controller.type' listing the names registered for the family.
std::shared_ptr<const ControllerSpec> read_controller(Section& ctl, const ControllerWorld& w,
                                                      const std::string& def);

// Registers at static initialisation: `static ControllerRegistration reg{{"my_pd", ...}};`
struct ControllerRegistration {
  explicit ControllerRegistration(ControllerType type) { register_controller(std::move(type)); }
};

}  // namespace slung::scenario
