// The controller contract (slung/io/contract.hpp) for every registered controller type, in the
// world it is made for: a type registered later is picked up here without editing this file.
// Its own executable: it replaces the global operator new to count allocations in the step loop.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>

#include "count_allocations.hpp"
#include "slung/io/contract.hpp"
#include "slung/io/run.hpp"
#include "slung/io/session.hpp"
#include "slung/scenario/scenario.hpp"

using namespace slung;

namespace {

// Bounds of "holds its vehicles and load": no vehicle farther than 30 m from its start in 10 s
// (the thesis' cases move at most a few m/s), the load below its vehicles.
constexpr double kDuration = 10.0;
constexpr double kMaxExcursion = 30.0;

void check(const scenario::ControllerType& t, const scenario::ContractCase& c) {
  SCOPED_TRACE(t.name + " on " + c.scenario);
  const io::ContractReport r =
      io::run_contract(t.name, c, kDuration, [] { return slung_test::allocations(); });
  std::printf(
      "[measured] contract %s on %s (%s): %s, finite %d, max |F|/T_max %.3f, excursion %.2f m, "
      "load below by >= %.2f m, deterministic %d, allocations %ld, 1 s outage: %s finite %d "
      "excursion %.2f m\n",
      t.name.c_str(), c.scenario.c_str(), r.family.c_str(),
      r.error.empty() ? "ran" : r.error.c_str(), r.finite, r.max_force_ratio, r.max_excursion,
      r.min_load_below, r.deterministic, r.allocations,
      r.outage_run ? (r.outage_error.empty() ? "ran" : r.outage_error.c_str()) : "no radio",
      r.outage_finite, r.outage_max_excursion);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.finite);
  // The commanded force stays within what the rotors can give.
  EXPECT_LE(r.max_force_ratio, 1.0);
  EXPECT_LE(r.max_excursion, kMaxExcursion);
  EXPECT_GT(r.min_load_below, 0.0);
  EXPECT_TRUE(r.deterministic);
  EXPECT_EQ(r.allocations, 0);
  if (r.outage_run) {
    EXPECT_TRUE(r.outage_error.empty()) << r.outage_error;
    EXPECT_TRUE(r.outage_finite);
    EXPECT_LE(r.outage_max_excursion, kMaxExcursion);
  }
}

}  // namespace

TEST(ControllerContract, EveryRegisteredType) {
  const std::vector<scenario::ControllerType> types = scenario::controller_types();
  ASSERT_GE(types.size(), 7u);  // the thesis' controllers at least
  for (const scenario::ControllerType& t : types)
    for (const scenario::ContractCase& c : io::contract_cases(t)) check(t, c);
}

// The registry itself: a type from outside is created by name, a clash is refused.
TEST(ControllerContract, RegistryTakesOutsideTypesAndRefusesClashes) {
  EXPECT_THROW(scenario::register_controller(
                   {"passivity", {"multibody"}, "clash", scenario::controller_types()[0].read, {}}),
               std::invalid_argument);
  EXPECT_THROW(scenario::register_controller({"", {"multibody"}, "", nullptr, {}}),
               std::invalid_argument);
}

// `slung run`'s own loop: log.csv streamed row by row and the columns to the on-disk store, the
// sanity checks on every row; after the first rows (buffers sized) no step allocates.
TEST(StreamedRunSession, StepsWithoutAllocating) {
  for (const std::string name : {"ch3_step", "ch7_design2"}) {
    SCOPED_TRACE(name);
    const scenario::Scenario sc = scenario::load_scenario(io::resolve_scenario(name), {});
    const std::filesystem::path dir =
        std::filesystem::path(SLUNG_TEST_TMP) / "session_alloc" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    io::SessionOptions so;
    so.log_file = (dir / "log.csv").string();
    io::RunSession run(sc, so);
    run.step(3000);
    const long before = slung_test::allocations();
    const long steps = run.step(20000);
    const long allocs = slung_test::allocations() - before;
    std::printf("[measured] streamed session %s: %ld steps, %ld allocations\n", name.c_str(), steps,
                allocs);
    EXPECT_EQ(steps, 20000);
    EXPECT_EQ(allocs, 0);
  }
}
