// Behaviour is preserved: every column of every bundled scenario's log recorded in
// tests/golden/log_columns.tsv (written by scripts/golden_logs.py from the runs of the commit
// before the agent/controller boundary) must come out bit for bit the same. New columns are
// allowed; a moved number fails, naming the scenario, the column and the first row that moved.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "slung/io/run.hpp"
#include "slung/scenario/scenario.hpp"

using namespace slung;

namespace {

struct Golden {
  long rows = 0;
  std::uint64_t hash = 0;
};

// FNV-1a 64 over the little-endian bytes of each double (scripts/golden_logs.py).
void fnv(std::uint64_t& h, double v) {
  unsigned char b[8];
  std::memcpy(b, &v, 8);
  for (unsigned char c : b) h = (h ^ c) * 0x100000001B3ULL;
}

// Per column of the scenario's log: rows and hash, from a run to the end.
template <class Sim>
std::map<std::string, Golden> hash_run(const typename Sim::Model& model, std::uint64_t seed) {
  Sim sim(model, seed);
  const std::vector<std::string> names = sim.columns();
  std::vector<Golden> g(names.size(), Golden{0, 0xCBF29CE484222325ULL});
  std::vector<double> row(names.size());
  while (true) {
    if (sim.log_due()) {
      sim.log_row(row.data());
      for (std::size_t i = 0; i < row.size(); ++i) {
        fnv(g[i].hash, row[i]);
        ++g[i].rows;
      }
    }
    if (sim.done()) break;
    if (auto e = sim.step()) {
      ADD_FAILURE() << *e;
      break;
    }
  }
  std::map<std::string, Golden> out;
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i]] = g[i];
  return out;
}

}  // namespace

TEST(GoldenLogs, EveryBundledScenarioKeepsEveryRecordedColumn) {
  std::ifstream in(SLUNG_GOLDEN_LOGS);
  ASSERT_TRUE(in) << SLUNG_GOLDEN_LOGS;
  std::map<std::string, std::map<std::string, Golden>> golden;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string scenario, column, hash;
    Golden g;
    ss >> scenario >> column >> g.rows >> hash;
    g.hash = std::stoull(hash, nullptr, 16);
    golden[scenario][column] = g;
  }
  ASSERT_GE(golden.size(), 26u);
  long columns = 0;
  for (const auto& [name, cols] : golden) {
    SCOPED_TRACE(name);
    const scenario::Scenario sc = scenario::load_scenario(io::resolve_scenario(name), {});
    std::map<std::string, Golden> now;
    if (sc.family == "recovery")
      now = hash_run<RecoverySim>(sc.recovery, sc.seed);
    else if (sc.family == "multibody")
      now = hash_run<MultibodySim>(sc.multibody, sc.seed);
    else
      now = hash_run<SingleLiftSim>(sc.single_lift, sc.seed);
    int moved = 0;
    for (const auto& [col, g] : cols) {
      const auto it = now.find(col);
      if (it == now.end()) {
        ADD_FAILURE() << name << ": column " << col << " is gone";
        continue;
      }
      if (it->second.rows != g.rows || it->second.hash != g.hash) {
        if (++moved <= 5) ADD_FAILURE() << name << ": column " << col << " moved";
      }
      ++columns;
    }
    EXPECT_EQ(moved, 0) << name << ": " << moved << " columns moved";
  }
  std::printf("[measured] golden logs: %ld recorded columns of %zu bundled scenarios identical\n",
              columns, golden.size());
}
