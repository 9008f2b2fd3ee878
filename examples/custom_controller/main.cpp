// custom_controller SCENARIO --out DIR [--set key=value]... [--contract]
// Runs a scenario (a bundled name or a path) with controller.type: example_pd (example_pd.cpp)
// and writes the normal run folder; --contract instead flies slung's controller contract on it.
// Exit codes as slung's: 0 ok, 1 the run failed, 2 bad input.
#include <cstdio>
#include <slung/io/contract.hpp>
#include <slung/io/run.hpp>
#include <slung/scenario/scenario.hpp>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::string file, out;
  std::vector<std::string> sets;
  bool contract = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--set" && i + 1 < argc)
      sets.push_back(argv[++i]);
    else if (a == "--contract")
      contract = true;
    else if (file.empty() && a[0] != '-')
      file = a;
    else {
      std::fprintf(stderr,
                   "usage: custom_controller SCENARIO --out DIR [--set k=v]... [--contract]\n");
      return 2;
    }
  }
  if (file.empty() || (out.empty() && !contract)) {
    std::fprintf(stderr,
                 "usage: custom_controller SCENARIO --out DIR [--set k=v]... [--contract]\n");
    return 2;
  }
  sets.push_back("controller.type=example_pd");
  try {
    if (contract) {
      const slung::io::ContractReport r =
          slung::io::run_contract("example_pd", {file, sets}, 10.0, {});
      std::printf(
          "example_pd on %s: %s, finite %d, max |F|/T_max %.3f, excursion %.2f m, "
          "deterministic %d\n",
          file.c_str(), r.error.empty() ? "ran" : r.error.c_str(), r.finite, r.max_force_ratio,
          r.max_excursion, r.deterministic);
      const bool ok = r.error.empty() && r.finite && r.max_force_ratio <= 1.0 &&
                      r.max_excursion <= 30.0 && r.deterministic;
      return ok ? 0 : 1;
    }
    const slung::scenario::Scenario sc =
        slung::scenario::load_scenario(slung::io::resolve_scenario(file), sets);
    const slung::io::RunResult r = slung::io::run_scenario(sc, {out, true, true});
    if (!r.ok) {
      std::fprintf(stderr, "custom_controller: run failed: %s\n", r.error.c_str());
      return 1;
    }
    std::printf("wrote %s/ (log.csv, summary.json, scenario.yaml): %ld steps\n", out.c_str(),
                r.physics_steps);
    return 0;
  } catch (const slung::scenario::ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_controller: %s\n", e.what());
    return 2;
  }
}
