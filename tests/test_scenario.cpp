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
  // The latency is what is wrong, and it was set on the command line.
  std::string e = error_of(text, {"sensors.gnss.latency=0.2005"});
  EXPECT_NE(e.find("--set sensors.gnss.latency: key 'sensors.gnss.latency'"), std::string::npos)
      << e;
  EXPECT_NE(e.find("latency 0.200500 s"), std::string::npos) << e;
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

// ---------------------------------------------------------------------------------------------
// The strict language (issue 13): duplicate keys, documents, integers, echoes, derived defaults.

namespace {

std::string bundled_text(const std::string& name) {
  std::ifstream in(std::string(SLUNG_SCENARIO_DIR) + "/" + name + ".yaml");
  return {(std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()};
}

// The error of a bundled scenario (as a copy in the test folder) with --set overrides.
std::string bundled_error(const std::string& name, const std::vector<std::string>& sets) {
  return error_of(bundled_text(name), sets);
}

}  // namespace

// What the duplicate-key check relies on: yaml-cpp keeps both pairs of a duplicated key in the
// mapping, and lookup returns the first.
TEST(ScenarioStrict, YamlCppKeepsBothPairsOfADuplicateKey) {
  const YAML::Node n = YAML::Load("a: 1\nb: {c: 2, c: 3}\na: 4\n");
  EXPECT_EQ(n.size(), 3u);
  EXPECT_EQ(n["a"].as<int>(), 1);
  EXPECT_EQ(n["b"].size(), 2u);
  EXPECT_EQ(n["b"]["c"].as<int>(), 2);
}

TEST(ScenarioStrict, DuplicateKeysNameBothLines) {
  EXPECT_EQ(error_of(replace(kBase, "  mass: 2.5\n", "  mass: 2.5\n  mass: 3\n")),
            file() + ":7: key 'uav.mass': duplicate key (first at line 6)");
  EXPECT_EQ(error_of(std::string(kBase) + "uav:\n  mass: 1\n"),
            file() + ":15: key 'uav': duplicate key (first at line 5)");
  EXPECT_EQ(error_of(std::string(kBase) + "sim: {dt: 0.01}\n"),
            file() + ":15: key 'sim': duplicate key (first at line 2)");
  // Inside a list item, and in a flow mapping.
  EXPECT_EQ(error_of(replace(kBase, "{p: [1, 0, -10]}", "{p: [1, 0, -10], p: [2, 0, -10]}")),
            file() +
                ":14: key 'controller.trajectory.waypoints[0].p': duplicate key (first at "
                "line 14)");
  // A --set value that is a mapping.
  EXPECT_EQ(error_of(kBase, {"wind={mean: [1,0,0], mean: [2,0,0]}"}),
            file() + ": --set wind: key 'wind.mean': duplicate key (twice in the --set value)");
}

TEST(ScenarioStrict, OneDocumentThatIsAMapping) {
  EXPECT_EQ(error_of(std::string(kBase) + "---\nsim: {dt: 0.01}\n"),
            file() + ":15: a second YAML document is not allowed");
  EXPECT_EQ(error_of(std::string(kBase) + "---\n"), "");  // an empty one is harmless
  const std::string mapping = ":1: the scenario must be a mapping of keys to values";
  EXPECT_EQ(error_of("42\n"), file() + mapping);
  EXPECT_EQ(error_of("42\n", {"uav.mass=2"}), file() + mapping);
  EXPECT_EQ(error_of("[1, 2]\n", {"uav.mass=2"}), file() + mapping);
  EXPECT_EQ(error_of("# only a comment\n"),
            file() + ":1: the scenario file is empty (it must be a mapping of keys to values)");
  EXPECT_EQ(error_of(""),
            file() + ":1: the scenario file is empty (it must be a mapping of keys to values)");
  EXPECT_EQ(error_of("? [1, 2]\n: 3\n"),
            file() + ":1: a key must be a plain name, not a list or a mapping");
}

TEST(ScenarioStrict, IntegersAreRangeChecked) {
  const std::string f = std::string(SLUNG_SCENARIO_DIR) + "/ch7_design2.yaml";
  std::string e = bundled_error("ch7_design2", {"uavs[99999999999999999999].mass=1"});
  EXPECT_EQ(e,
            "--set uavs[99999999999999999999].mass=1: 'uavs' has 3 items (index "
            "99999999999999999999 given)");
  e = error_of(replace(kBase, "  dt: 0.001", "  dt: 0.001\n  seed: 99999999999999999999"));
  EXPECT_EQ(e, file() + ":5: key 'sim.seed': must be in [0, 2147483647] (got 1e+20)");
  e = error_of(replace(kBase, "  dt: 0.001", "  dt: 0.001\n  seed: 2147483648"));
  EXPECT_EQ(e, file() + ":5: key 'sim.seed': must be in [0, 2147483647] (got 2147483648)");
  EXPECT_EQ(error_of(replace(kBase, "  dt: 0.001", "  dt: 0.001\n  seed: 2147483647")), "");
  e = bundled_error("ch7_design2_outage", {"links.queue=1e30"});
  EXPECT_NE(e.find("--set links.queue: key 'links.queue': must be in [1, 100000] (got 1e+30)"),
            std::string::npos)
      << e;
}

TEST(ScenarioStrict, EchoedValuesAreCut) {
  const std::string big(200000, 'a');
  const std::string e = error_of(replace(kBase, "mass: 2.5", "mass: " + big));
  EXPECT_EQ(e, file() + ":6: key 'uav.mass': must be a number (got '" + std::string(80, 'a') +
                   "\u2026' (200000 characters))");
  const std::string c = error_of(kBase, {"sim.integrator=" + std::string(5000, 'x')});
  EXPECT_LT(c.size(), 300u) << c;
  EXPECT_NE(c.find("(5000 characters)"), std::string::npos) << c;
  // Control characters and bytes that are not UTF-8 never reach the line as they are.
  const std::string n = error_of(kBase, {"sim.integrator=\"a\\nb\""});
  EXPECT_NE(n.find("(got 'a\\nb')"), std::string::npos) << n;
  EXPECT_EQ(n.find('\n'), std::string::npos) << n;
  EXPECT_EQ(echo("x\xff"), "'x\\xff'");
}

// A check that fails on a default names the key the user set that made it fail.
TEST(ScenarioStrict, DerivedDefaultsBlameWhatTheUserWrote) {
  const std::string text = bundled_text("ch3_step");
  EXPECT_EQ(error_of(text, {"sim.dt=0.05", "controller.period=0.05", "sensors.period=0.05",
                            "log.rate_hz=20"}),
            file() +
                ": --set sim.dt: key 'sim.dt': 0.05 s is longer than the default "
                "sensors.imu.period = 0.01 s; set sensors.imu.period too");
  EXPECT_EQ(error_of(text, {"sim.dt=0.003"}),
            file() +
                ": --set sim.dt: key 'sim.dt': 0.003 s does not divide the sim.duration = "
                "40 s into whole physics steps");
  EXPECT_EQ(error_of(text, {"sim.dt=1e-300"}),
            file() + ": --set sim.dt: key 'sim.dt': must be at least 1e-06 s (got 1e-300)");
  EXPECT_EQ(error_of(text, {"sim.duration=1e9"}),
            file() +
                ": --set sim.duration: key 'sim.duration': sim.duration = 1000000000 s at "
                "sim.dt = 0.001 s is 1e+12 physics steps, over sim.max_steps = 1e+08 (raise it "
                "with --set sim.max_steps=N to run it)");
  // The limit is a key: raised, the same run validates; lowered, a short one does not.
  EXPECT_EQ(error_of(text, {"sim.duration=2e5", "sim.max_steps=2e8"}), "");
  EXPECT_EQ(error_of(text, {"sim.duration=2e5"}),
            file() +
                ": --set sim.duration: key 'sim.duration': sim.duration = 200000 s at "
                "sim.dt = 0.001 s is 2e+08 physics steps, over sim.max_steps = 1e+08 (raise it "
                "with --set sim.max_steps=N to run it)");
  // In the file: dt written, duration the default.
  EXPECT_EQ(error_of(replace(kBase, "  duration: 2\n", "")),
            "");  // 40 s at 1 ms
  EXPECT_EQ(error_of(replace(replace(kBase, "  duration: 2\n", ""), "dt: 0.001", "dt: 0.003")),
            file() +
                ":3: key 'sim.dt': 0.003 s does not divide the default sim.duration = 40 "
                "s into whole physics steps; set sim.duration too");
  // thrust_min against the default thrust_max.
  EXPECT_EQ(error_of(kBase, {"uav.thrust_min=70"}),
            file() +
                ": --set uav.thrust_min: key 'uav.thrust_min': 70 N is not below the "
                "default uav.thrust_max = 60 N; set uav.thrust_max too");
  // A controller period the user's dt does not divide.
  EXPECT_EQ(error_of(kBase, {"sim.dt=0.004"}),
            file() +
                ": --set sim.dt: key 'sim.dt': 0.004 s does not divide the default "
                "sensors.period = 0.01 s; set sensors.period too");
  // The Ch. 8 runway and the fixed-wing's start on the landing leg.
  std::string e = bundled_error("ch8_recovery", {"runway={r_c: 250}"});
  EXPECT_NE(e.find("--set runway: key 'runway.r_c': 250 m is not shorter than the default "
                   "runway.length = 200 m; set runway.length too"),
            std::string::npos)
      << e;
  e = bundled_error("ch8_recovery", {"runway.r_c=250"});  // the file's length: blamed
  EXPECT_NE(e.find(":18: key 'runway.length': must be > r_c = 250 (got 200)"), std::string::npos)
      << e;
  e = bundled_error("ch3_step_damped", {"controller.period=0.03"});
  EXPECT_NE(e.find("key 'controller.sigmoid.window'"), std::string::npos) << e;
  EXPECT_EQ(e.find(":0:"), std::string::npos) << e;
}

// No message ever names line 0: keys made by --set have no line of their own.
TEST(ScenarioStrict, NoLineZero) {
  for (const std::vector<std::string>& sets : std::vector<std::vector<std::string>>{
           {"sim.dt=0.05", "controller.period=0.05", "sensors.period=0.05", "log.rate_hz=20"},
           {"sensors.imu.period=0.0105"},
           {"controller.sigmoid.window=0.0105"},
           {"wind.dryden.airspeed=0"},
           {"log={rate_hz: 7}"}}) {
    const std::string e = error_of(kBase, sets);
    EXPECT_FALSE(e.empty()) << sets[0];
    EXPECT_EQ(e.find(":0:"), std::string::npos) << e;
    EXPECT_NE(e.find(": --set "), std::string::npos) << e;
  }
}

TEST(ScenarioStrict, BadYamlAndUnreadableFiles) {
  const std::string deep = error_of(std::string(10000, '['));
  EXPECT_EQ(deep.rfind(file() + ":1: invalid YAML: nested more than ", 0), 0u) << deep;
  EXPECT_EQ(deep.find("bad file"), std::string::npos) << deep;
  const std::string tab = error_of("sim:\n\tdt: 1\n");
  EXPECT_EQ(tab.rfind(file() + ":2: invalid YAML: ", 0), 0u) << tab;
  fs::create_directories(dir() + "/folder.yaml");
  try {
    load_scenario(dir() + "/folder.yaml", {});
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir() + "/folder.yaml: cannot read the scenario file: Is a directory");
  }
  try {
    load_scenario(dir() + "/missing.yaml", {});
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir() + "/missing.yaml: cannot open the scenario file: No such file or directory");
  }
  // An alias that refers to itself.
  const std::string self = error_of(std::string(kBase) + "wind: &w {mean: [0, 0, 0], x: *w}\n");
  EXPECT_NE(self.find("levels deep (an alias to itself?)"), std::string::npos) << self;
}

TEST(ScenarioStrict, ASetOfAListIsBlamedOnTheSet) {
  EXPECT_EQ(error_of(kBase, {"wind.gusts=[{start: 5, duration: -2, amplitude: [1,0,0]}]"}),
            file() + ": --set wind.gusts: key 'wind.gusts[0].duration': must be > 0 (got -2)");
  EXPECT_EQ(error_of(kMultibody, {"uavs[1]={mass: -2, initial: {p: [-1.5, 0, -10]}}"}),
            file() + ": --set uavs[1]: key 'uavs[1].mass': must be > 0 (got -2)");
}

TEST(ScenarioStrict, KinematicMuOf90IsRejected) {
  std::string e = bundled_error("ch5_formation", {"controller.mu_d_deg=[90, 45, 45]"});
  EXPECT_EQ(e, file() +
                   ": --set controller.mu_d_deg: key 'controller.mu_d_deg': must be in "
                   "[-89, 89] (got 90)");
  e = bundled_error("ch5_formation", {"controller.mu_d_deg=[-10, -10, 0]"});
  EXPECT_NE(e.find("no wire points up from the load"), std::string::npos) << e;
}

TEST(ScenarioStrict, NameIsAPlainFileName) {
  for (const auto& [set, msg] : std::vector<std::pair<std::string, std::string>>{
           {"name=/abs/dir", "must be a plain file name, without '/' or '\\' (got '/abs/dir')"},
           {"name=../../x", "must be a plain file name, without '/' or '\\'"},
           {"name=\"\"", "must not be empty"},
           {"name=..", "must not be '.' or '..'"},
           {"name=\"a\\tb\"", "must not contain control characters (got 'a\\tb')"},
           {"name=\xff", "must be UTF-8 text (got '\\xff')"},
           {"name=" + std::string(101, 'n'), "must be at most 100 bytes (got 101 bytes)"}}) {
    const std::string e = error_of(kBase, {set});
    EXPECT_NE(e.find(": --set name: key 'name': " + msg), std::string::npos) << set << ": " << e;
  }
  EXPECT_EQ(error_of(kBase, {"name=" + std::string(100, 'n')}), "");
  // The default, the file's stem, is checked too.
  const std::string bad = dir() + "/..yaml";
  std::ofstream(bad) << replace(kBase, "name: t\n", "");
  try {
    load_scenario(bad, {});
    ADD_FAILURE();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), bad +
                                         ":1: key 'name': the default name, the file name's "
                                         "stem '.', must not be '.' or '..'; set name");
  }
}

TEST(ScenarioStrict, ThrustMustLiftTheVehicleAndItsShare) {
  // The default thrust_max: the mass the user set is blamed.
  std::string e = bundled_error("ch3_step", {"load.mass=20"});
  EXPECT_EQ(e, file() +
                   ": --set load.mass: key 'load.mass': 20 kg is too heavy for the default "
                   "uav.thrust_max = 60 N: the vehicle and its share of the load need >= "
                   "264.9 N with a 20 % margin (uav 2.5 kg + load 20 kg / 1, g = 9.81); set "
                   "uav.thrust_max too");
  e = bundled_error("ch3_step", {"uav.mass=1e300"});
  EXPECT_NE(e.find("--set uav.mass: key 'uav.mass': 1e+300 kg is too heavy"), std::string::npos)
      << e;
  // A thrust_max the user wrote.
  e = error_of(replace(kBase, "  mass: 2.5\n", "  mass: 2\n  thrust_max: 25\n"), {"load.mass=1"});
  EXPECT_EQ(e, file() +
                   ":7: key 'uav.thrust_max': 25 N cannot lift the vehicle and its share of "
                   "the load with a 20 % margin: needs >= 35.32 N (uav 2 kg + load 1 kg / 1, "
                   "g = 9.81)");
  // Multibody: the load shared by the vehicles on cables to it.
  e = error_of(kMultibody, {"load.mass=100"});
  EXPECT_NE(e.find("--set load.mass: key 'load.mass': 100 kg is too heavy for the default "
                   "uavs[0].thrust_max = 60 N"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("(uav 2.5 kg + load 100 kg / 2, g = 9.81)"), std::string::npos) << e;
  e = error_of(kMultibody, {"uavs[1].thrust_max=20"});
  EXPECT_NE(e.find("--set uavs[1].thrust_max: key 'uavs[1].thrust_max': 20 N cannot lift"),
            std::string::npos)
      << e;
  // Recovery: half the net and half the fixed-wing each.
  e = bundled_error("ch8_recovery", {"fixed_wing.mass=10"});
  EXPECT_NE(e.find(":8: key 'uav.thrust_max': 50 N cannot lift"), std::string::npos) << e;
  EXPECT_NE(e.find("(uav 2.2 kg + net 0.6 kg / 2 + fixed-wing 10 kg / 2, g = 9.81)"),
            std::string::npos)
      << e;
}

TEST(ScenarioStrict, CoincidentFormationsAreRejected) {
  std::string e = bundled_error("ch7_design2", {"controller.desired[2].p=[2, 0.2, 0]"});
  EXPECT_EQ(e, file() +
                   ": --set controller.desired[2].p: key 'controller.desired[2].p': [2, 0.2, "
                   "0] is 0.2 m from controller.desired[1].p = [2, 0, 0]: two vehicles "
                   "cannot hold one point (at least 0.5 m apart)");
  e = bundled_error("ch7_design2", {"controller.desired[1].p=[5, 0, 0]"});
  EXPECT_NE(e.find("their cables to the load (2 m + 2 m) reach at most 4 m apart"),
            std::string::npos)
      << e;
  e = bundled_error("ch5_formation", {"controller.l_d_deg=[0, 120, 0]"});
  EXPECT_EQ(e, file() +
                   ": --set controller.l_d_deg: key 'controller.l_d_deg': "
                   "controller.l_d_deg[0] = 0 and controller.l_d_deg[2] = 0 put vehicles 1 "
                   "and 3 0 m apart (at least 0.5 m)");
  e = bundled_error("ch6_circle", {"controller.formation.l_deg=[0, 360, 120]"});
  EXPECT_NE(e.find("key 'controller.formation.l_deg': controller.formation.l_deg[0] = 0 and "
                   "controller.formation.l_deg[1] = 360 put vehicles 1 and 2"),
            std::string::npos)
      << e;
}

// Parameters that size a delay line are bounded (at validation, not by std::bad_alloc in the run).
TEST(ScenarioStrict, BufferedDelaysAreBounded) {
  for (const auto& [set, msg] : std::vector<std::pair<std::string, std::string>>{
           {"load.length=1e12", "--set load.length: key 'load.length': a 1000000000000 m pendulum"},
           {"controller.model.length=1e12", "key 'controller.model.length': a 1000000000000 m"},
           {"controller.delayed_feedback.delay_factor=1e9",
            "key 'controller.delayed_feedback.delay_factor': gives a delay of"},
           {"controller.sigmoid.window=1e9",
            "key 'controller.sigmoid.window': is 1e+11 control periods (at most 1e+06)"}}) {
    const std::string e = bundled_error("ch3_step_damped", {set});
    EXPECT_NE(e.find(msg), std::string::npos) << e;
  }
  std::string e = bundled_error("ch3_step_rtk", {"sensors.load_cell.latency=1e9"});
  EXPECT_NE(e.find("key 'sensors.load_cell.latency': 1000000000 s is 1e+11 samples"),
            std::string::npos)
      << e;
  e = bundled_error("ch3_step_rtk_fused", {"sensors.nav.history=1e12"});
  EXPECT_NE(e.find("key 'sensors.nav.history': 1000000000000 s is 1e+14 IMU samples"),
            std::string::npos)
      << e;
}

// Every bundled scenario passes the new bounds (and so keeps its runs).
TEST(ScenarioStrict, BundledScenariosStillLoad) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(SLUNG_SCENARIO_DIR)) {
    if (f.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_scenario(f.path().string(), {})) << f.path();
    ++n;
  }
  EXPECT_GE(n, 20);
}
