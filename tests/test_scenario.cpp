// Scenario validation: every bad input is one clear line naming file, line and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "slung/control/controllers.hpp"
#include "slung/scenario/scenario.hpp"

using namespace slung::scenario;
namespace fs = std::filesystem;

namespace {

const char* kBase = R"(name: t
sim:
  duration: 2
  dt: 0.001
uav:
  mass: 2.5
load:
  mass: 0.25
  length: 4.2
controller:
  period: 0.01
  trajectory:
    waypoints:
      - {p: [1, 0, -10]}
)";

// Each test has its own folder: ctest runs tests as parallel processes.
std::string dir() {
  return std::string(SLUNG_TEST_TMP) + "/scenario_" +
         ::testing::UnitTest::GetInstance()->current_test_info()->name();
}

std::string write(const std::string& name, const std::string& text) {
  fs::create_directories(dir());
  const std::string path = dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

// The error message for a document, or "" when it loads.
std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  const std::string f = write("case.yaml", text);
  try {
    load_scenario(f, sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string file() {
  return dir() + "/case.yaml";
}

}  // namespace

TEST(Scenario, BaseLoads) {
  EXPECT_EQ(error_of(kBase), "");
}

TEST(Scenario, NegativeMassNamesFileLineKey) {
  EXPECT_EQ(error_of(replace(kBase, "mass: 2.5", "mass: -1")),
            file() + ":6: key 'uav.mass': must be > 0 (got -1)");
}

TEST(Scenario, ZeroLength) {
  EXPECT_EQ(error_of(replace(kBase, "length: 4.2", "length: 0")),
            file() + ":9: key 'load.length': must be > 0 (got 0)");
}

TEST(Scenario, UnknownKeySuggestsNearest) {
  EXPECT_EQ(error_of(replace(kBase, "  mass: 2.5", "  mass: 2.5\n  inertai: [0.03, 0.03, 0.05]")),
            file() + ":7: key 'uav.inertai': unknown key (did you mean 'uav.inertia'?)");
  EXPECT_EQ(error_of(replace(kBase, "sim:", "simm: {}\nsim:")),
            file() + ":2: key 'simm': unknown key (did you mean 'sim'?)");
}

TEST(Scenario, WrongType) {
  EXPECT_EQ(error_of(replace(kBase, "mass: 2.5", "mass: heavy")),
            file() + ":6: key 'uav.mass': must be a number (got 'heavy')");
  EXPECT_EQ(error_of(replace(kBase, "mass: 2.5", "mass: [1, 2]")),
            file() + ":6: key 'uav.mass': must be a number");
  EXPECT_EQ(
      error_of(replace(kBase, "  period: 0.01", "  period: 0.01\n  shaper: {enabled: maybe}")),
      file() + ":12: key 'controller.shaper.enabled': must be true or false (got 'maybe')");
}

TEST(Scenario, MissingRequiredKey) {
  EXPECT_EQ(error_of(replace(kBase, "  length: 4.2\n", "")),
            file() + ":7: key 'load.length': is required");
}

TEST(Scenario, NonFiniteNumbers) {
  EXPECT_EQ(error_of(replace(kBase, "mass: 2.5", "mass: .nan")),
            file() + ":6: key 'uav.mass': must be a finite number (got '.nan')");
  EXPECT_EQ(error_of(replace(kBase, "length: 4.2", "length: .inf")),
            file() + ":9: key 'load.length': must be a finite number (got '.inf')");
}

TEST(Scenario, ControllerPeriodMustBeMultipleOfDt) {
  EXPECT_EQ(error_of(replace(kBase, "period: 0.01", "period: 0.0105")),
            file() +
                ":11: key 'controller.period': must be a whole multiple of the physics step "
                "sim.dt = 0.001 s (got 0.0105)");
}

TEST(Scenario, BadChoice) {
  EXPECT_EQ(error_of(replace(kBase, "  dt: 0.001", "  dt: 0.001\n  integrator: euler")),
            file() + ":5: key 'sim.integrator': must be one of rk4, rk45 (got 'euler')");
}

TEST(Scenario, InvalidYamlSyntax) {
  const std::string e = error_of("sim: {duration: 2\nuav: [\n");
  EXPECT_EQ(e.rfind(file() + ":", 0), 0u) << e;
  EXPECT_NE(e.find("invalid YAML"), std::string::npos) << e;
}

TEST(Scenario, OverridesApplyAndAreReportedAsSuch) {
  const std::string f = write("case.yaml", kBase);
  const Scenario s = load_scenario(f, {"uav.mass=2.2", "controller.model.load_mass=0.325"});
  EXPECT_DOUBLE_EQ(s.single_lift.plant.m_c, 2.2);
  EXPECT_DOUBLE_EQ(dynamic_cast<const slung::BacksteppingSpec&>(*s.single_lift.controller)
                       .params.backstepping.model.m_L,
                   0.325);
  EXPECT_DOUBLE_EQ(s.single_lift.plant.m_L, 0.25);
  EXPECT_EQ(error_of(kBase, {"uav.mass=-1"}),
            file() + ": --set uav.mass: key 'uav.mass': must be > 0 (got -1)");
  EXPECT_EQ(error_of(kBase, {"uav.mas=2"}),
            file() + ": --set uav.mas: key 'uav.mas': unknown key (did you mean 'uav.mass'?)");
}

// The resolved scenario (defaults filled in) loads back to the same resolved scenario.
TEST(Scenario, ResolvedScenarioRoundTrips) {
  const std::string f = write("case.yaml", kBase);
  const Scenario a = load_scenario(f, {});
  const std::string text = resolved_yaml(a);
  EXPECT_NE(text.find("bandwidth"), std::string::npos);  // a default that was filled in
  const Scenario b = load_scenario(write("resolved.yaml", text), {});
  EXPECT_EQ(resolved_yaml(b), text);
  EXPECT_DOUBLE_EQ(b.single_lift.autopilot.bandwidth, a.single_lift.autopilot.bandwidth);
}

TEST(Scenario, EditDistance) {
  EXPECT_EQ(edit_distance("mass", "mas"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
}

namespace {

const char* kMultibody = R"(model: multibody
sim: {duration: 1, dt: 0.001}
uavs:
  - mass: 2.5
    initial: {p: [1.5, 0, -10]}
  - mass: 2.5
    initial: {p: [-1.5, 0, -10]}
load:
  mass: 0.5
  initial: {p: [0, 0, -8]}
cables:
  - {from: uav1, to: load, length: 2.5}
  - {from: uav2, to: load, length: 2.5}
)";

}  // namespace

TEST(Scenario, MultibodyLoads) {
  EXPECT_EQ(error_of(kMultibody), "");
  const Scenario s = load_scenario(write("mb.yaml", kMultibody), {});
  EXPECT_EQ(s.family, "multibody");
  EXPECT_EQ(s.multibody.uavs.size(), 2u);
  EXPECT_EQ(s.multibody.mb.cables.size(), 2u);
  EXPECT_EQ(s.multibody.mb.cables[1].body_a, 1);
  EXPECT_EQ(s.multibody.mb.cables[1].body_b, 2);
}

TEST(Scenario, MultibodyUnknownBodyIsNamed) {
  EXPECT_EQ(error_of(replace(kMultibody, "{from: uav2, to: load", "{from: uav3, to: load")),
            file() + ":13: key 'cables[1].from': unknown body 'uav3' (bodies: uav1..uav2, load)");
}

TEST(Scenario, MultibodyInitialDistanceChecked) {
  // 2.5 m apart on a 2 m rigid cable: cannot be.
  EXPECT_EQ(error_of(replace(kMultibody, "{from: uav1, to: load, length: 2.5}",
                             "{from: uav1, to: load, length: 2.0}")),
            file() +
                ":12: key 'cables[0].length': the initial distance between the attachment "
                "points, 2.5 m, exceeds the cable length 2 m (a rigid cable cannot stretch)");
  // Shorter than the cable: must be marked slack.
  const std::string shorter = replace(kMultibody, "{from: uav1, to: load, length: 2.5}",
                                      "{from: uav1, to: load, length: 3.0}");
  EXPECT_EQ(error_of(shorter),
            file() +
                ":12: key 'cables[0].length': the initial distance between the attachment "
                "points, 2.5 m, is shorter than the cable length 3 m: set slack: true, or fix "
                "the initial positions");
  EXPECT_EQ(error_of(replace(shorter, "length: 3.0}", "length: 3.0, slack: true}")), "");
  // An elastic cable may start stretched.
  EXPECT_EQ(error_of(replace(kMultibody, "{from: uav1, to: load, length: 2.5}",
                             "{from: uav1, to: load, length: 2.4, kind: elastic}")),
            "");
}

TEST(Scenario, PassivityGraphMustBeConnected) {
  const std::string base = std::string(kMultibody) +
                           "controller:\n  type: passivity\n  graph:\n    type: edges\n"
                           "    edges:\n      - {head: 1, tail: 2}\n";
  EXPECT_EQ(error_of(base), "");
  const std::string three =
      replace(replace(base, "load:\n", "  - {mass: 2.5, initial: {p: [0, 1.5, -10]}}\nload:\n"),
              "  - {from: uav2, to: load, length: 2.5}\n",
              "  - {from: uav2, to: load, length: 2.5}\n  - {from: uav3, to: load, length: 2.5}\n");
  const std::string e = error_of(three);
  EXPECT_NE(e.find("key 'controller.graph.edges': the UAV graph is not connected (3 vehicles, 1 "
                   "edges)"),
            std::string::npos)
      << e;
}

// Chapter 6: the communication graph is an adjacency list; a one-way link, a wrong count or a
// disconnected graph is rejected with the key that is wrong.
TEST(Scenario, PathFollowingGraphChecked) {
  const std::string bundled = std::string(SLUNG_SCENARIO_DIR) + "/ch6_circle.yaml";
  std::ifstream in(bundled);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(error_of(text), "");
  const std::string adj = "adjacency: [[2, 3], [1, 3], [1, 2]]";
  std::string e = error_of(replace(text, adj, "adjacency: [[2], [1], []]"));
  EXPECT_NE(e.find("key 'controller.graph.adjacency': the communication graph is not connected"),
            std::string::npos)
      << e;
  e = error_of(replace(text, adj, "adjacency: [[2, 3], [3], [1, 2]]"));
  EXPECT_NE(e.find("links are bidirectional: vehicle 1 lists 2 but vehicle 2 does not list 1"),
            std::string::npos)
      << e;
  e = error_of(replace(text, adj, "adjacency: [[2, 3], [1, 3]]"));
  EXPECT_NE(e.find("must list the neighbours of each of the 3 vehicles"), std::string::npos) << e;
  e = error_of(replace(text, adj, "adjacency: [[2, 4], [1], [1]]"));
  EXPECT_NE(e.find("4 is not a whole number in [1, 3]"), std::string::npos) << e;
  e = error_of(replace(text, "decel_start: 41.887902047863911", "decel_start: 10"));
  EXPECT_NE(e.find("key 'controller.speed.decel_start': must be >= accel_end"), std::string::npos)
      << e;
}

// On-board sensors: timings must be whole numbers of physics steps; the radio's outage window
// must be ordered; unknown sensor keys are named.
TEST(Scenario, PlatformKeysChecked) {
  const std::string bundled = std::string(SLUNG_SCENARIO_DIR) + "/ch3_step_rtk_fused.yaml";
  std::ifstream in(bundled);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(error_of(text), "");
  std::string e = error_of(text, {"sensors.gnss.latency=0.2005"});
  EXPECT_NE(e.find("key 'sensors.gnss.period'"), std::string::npos) << e;
  EXPECT_NE(e.find("latency"), std::string::npos) << e;
  e = error_of(text, {"sensors.nav.mode=kalman"});
  EXPECT_NE(e.find("key 'sensors.nav.mode'"), std::string::npos) << e;
  e = error_of(text, {"sensors.gnss.sigma_fix=0.1"});
  EXPECT_NE(e.find("sigma_p_fix"), std::string::npos) << e;
  const std::string outage = std::string(SLUNG_SCENARIO_DIR) + "/ch7_design2_outage.yaml";
  std::ifstream in2(outage);
  const std::string t2((std::istreambuf_iterator<char>(in2)), std::istreambuf_iterator<char>());
  EXPECT_EQ(error_of(t2), "");
  e = error_of(replace(t2, "{start: 30.0, end: 30.3}", "{start: 30.0, end: 29.0}"));
  EXPECT_NE(e.find("key 'links.outages[0].end': must be >= start"), std::string::npos) << e;
}

// Sensors are set for every vehicle and refined per vehicle (uavs[k].sensors).
TEST(Scenario, PerVehicleSensorsRefineTheScenarioWide) {
  const Scenario sc =
      load_scenario(std::string(SLUNG_SCENARIO_DIR) + "/ch7_design2_rtk_fused.yaml",
                    {"uavs[1].sensors.nav.mode=raw", "uavs[2].sensors.gnss.latency=0.1"});
  ASSERT_EQ(sc.multibody.sensors.size(), 3u);
  EXPECT_FALSE(sc.multibody.sensors[0].perfect);
  EXPECT_EQ(sc.multibody.sensors[0].nav.mode, slung::NavMode::kFused);
  EXPECT_EQ(sc.multibody.sensors[1].nav.mode, slung::NavMode::kRaw);
  EXPECT_DOUBLE_EQ(sc.multibody.sensors[1].gnss.latency, 0.2);
  EXPECT_DOUBLE_EQ(sc.multibody.sensors[2].gnss.latency, 0.1);
  EXPECT_EQ(sc.multibody.sensors[2].nav.mode, slung::NavMode::kFused);
  // List items are addressed as the error messages print them; bad indices are named.
  const std::string f = std::string(SLUNG_SCENARIO_DIR) + "/ch7_design2.yaml";
  EXPECT_DOUBLE_EQ(load_scenario(f, {"uavs[2].mass=2.5"}).multibody.uavs[2].params.mass, 2.5);
  EXPECT_DOUBLE_EQ(load_scenario(f, {"uavs[2].mass=2.5"}).multibody.uavs[1].params.mass, 2.0);
  for (const auto& [set, msg] : std::vector<std::pair<std::string, std::string>>{
           {"uavs[3].mass=2", "'uavs' has 3 items (index 3 given)"},
           {"uavs[x].mass=2", "bad list index in 'uavs[x]'"},
           {"sim[0].dt=0.01", "'sim' is not a list"}}) {
    try {
      load_scenario(f, {set});
      ADD_FAILURE() << set;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(msg), std::string::npos) << e.what();
    }
  }
}

// controller.type goes through the registry: an unknown name is a FILE:LINE: key error that
// lists the types registered for the scenario's family; so is a missing required parameter.
TEST(Scenario, UnknownControllerTypeListsTheRegisteredOnes) {
  EXPECT_EQ(error_of(replace(kBase, "  period: 0.01\n", "  type: pid\n  period: 0.01\n")),
            file() + ":11: key 'controller.type': unknown controller 'pid' for a single_lift " +
                "scenario (registered: none, backstepping)");
  EXPECT_EQ(error_of(kBase, {"controller.type=passivity"}),
            file() + ": --set controller.type: key 'controller.type': unknown controller " +
                "'passivity' for a single_lift scenario (registered: none, backstepping)");
}

TEST(Scenario, ControllerMissingItsRequiredParameters) {
  const std::string no_waypoints =
      replace(kBase, "  trajectory:\n    waypoints:\n      - {p: [1, 0, -10]}\n",
              "  trajectory: {type: waypoints}\n");
  EXPECT_EQ(error_of(no_waypoints),
            file() + ":12: key 'controller.trajectory.waypoints': is required for trajectory " +
                "type 'waypoints' (a list of {p: [x, y, z]})");
}

TEST(Scenario, ControllerKeysOfAnotherTypeAreRejected) {
  // Passivity gains under the backstepping controller: unknown, with the nearest valid key.
  const std::string e =
      error_of(replace(kBase, "  period: 0.01\n", "  period: 0.01\n  design: 2\n"));
  EXPECT_NE(e.find(file() + ":12: key 'controller.design'"), std::string::npos) << e;
}
