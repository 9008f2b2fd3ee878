// A program of a slung user, built by tests/install_test.sh against an installed and moved
// prefix, once with pkg-config and once with find_package(slung). It lives outside the prefix,
// so the data folder comes from SLUNG_INSTALLED_DATA_DIR (CMake) or from argv[1] (pkg-config:
// `pkg-config --variable=slung_datadir slung`). It loads the bundled ch3_step, runs it into
// OUT_DIR and writes OUT_DIR/report.html, so every library links.
//
//   consumer OUT_DIR [DATA_DIR]
#include <cstdio>
#include <filesystem>
#include <string>

#include "slung/io/data_dir.hpp"
#include "slung/io/run.hpp"
#include "slung/report/report.hpp"
#include "slung/scenario/scenario.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: consumer OUT_DIR [DATA_DIR]\n");
    return 2;
  }
  if (argc > 2) slung::io::add_data_dir(argv[2]);
  const std::string out = argv[1];
  try {
    const auto sc =
        slung::scenario::load_scenario(slung::io::bundled_scenario_dir() + "/ch3_step.yaml", {});
    const auto res = slung::io::run_scenario(sc, {out, false, true});
    if (!res.ok) {
      std::fprintf(stderr, "consumer: run failed: %s\n", res.error.c_str());
      return 1;
    }
    std::string error;
    if (slung::report::write_report({out}, out + "/report.html", error) != 0) {
      std::fprintf(stderr, "consumer: report: %s\n", error.c_str());
      return 1;
    }
    std::printf("scenario %s\ndata %s\ntemplate %s\n", sc.name.c_str(),
                slung::io::data_dir().c_str(), slung::report::template_path().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
