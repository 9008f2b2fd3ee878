// The run-time data lookup (slung/io/data_dir.hpp): environment overrides, then share/slung
// relative to the executable (this test is build/tests/slung_tests, so build/share/slung),
// then registered folders; never the source tree.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "slung/io/data_dir.hpp"
#include "slung/report/report.hpp"

namespace fs = std::filesystem;
using namespace slung;

namespace {

// Unsets a variable for the test's scope and restores it after.
class EnvGuard {
 public:
  explicit EnvGuard(const char* name) : name_(name) {
    if (const char* v = std::getenv(name)) {
      had_ = true;
      old_ = v;
    }
    unsetenv(name);
  }
  ~EnvGuard() {
    if (had_)
      setenv(name_, old_.c_str(), 1);
    else
      unsetenv(name_);
  }
  EnvGuard(const EnvGuard&) = delete;
  EnvGuard& operator=(const EnvGuard&) = delete;

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

}  // namespace

TEST(DataDir, FoundBesideTheBuildTreeExecutable) {
  EnvGuard s("SLUNG_SCENARIOS"), t("SLUNG_REPORT_TEMPLATE");
  const auto cands = io::data_dir_candidates();
  ASSERT_GE(cands.size(), 2u);
  const fs::path exe_dir = fs::read_symlink("/proc/self/exe").parent_path();
  EXPECT_EQ(cands[0], (exe_dir / "share/slung").string());
  EXPECT_EQ(cands[1], (exe_dir.parent_path() / "share/slung").string());

  const std::string d = io::data_dir();
  ASSERT_FALSE(d.empty()) << io::data_dir_candidates_text();
  EXPECT_TRUE(fs::is_regular_file(fs::path(io::bundled_scenario_dir()) / "ch3_step.yaml"));
  EXPECT_EQ(io::bundled_scenario_dir(), (fs::path(d) / "scenarios").string());
  EXPECT_TRUE(fs::is_regular_file(io::report_template_path())) << io::report_template_path();
  EXPECT_EQ(report::template_path(), io::report_template_path());
#ifdef SLUNG_SCENARIO_DIR
  // The tests' own SLUNG_SCENARIO_DIR is the source folder; the lookup is not.
  EXPECT_NE(fs::weakly_canonical(io::bundled_scenario_dir()),
            fs::weakly_canonical(SLUNG_SCENARIO_DIR));
#endif
}

TEST(DataDir, EnvironmentOverridesEachItem) {
  EnvGuard s("SLUNG_SCENARIOS"), t("SLUNG_REPORT_TEMPLATE");
  setenv("SLUNG_SCENARIOS", "/somewhere/scenarios", 1);
  EXPECT_EQ(io::bundled_scenario_dir(), "/somewhere/scenarios");
  EXPECT_NE(io::report_template_path(), "");
  setenv("SLUNG_REPORT_TEMPLATE", "/somewhere/t.html", 1);
  EXPECT_EQ(io::report_template_path(), "/somewhere/t.html");
  EXPECT_EQ(report::template_path(), "/somewhere/t.html");
  // Empty means unset.
  setenv("SLUNG_SCENARIOS", "", 1);
  EXPECT_EQ(io::bundled_scenario_dir(), (fs::path(io::data_dir()) / "scenarios").string());
}

TEST(DataDir, RegisteredFoldersComeLastOnceEach) {
  const std::string extra = "/nonexistent/slung-data";
  io::add_data_dir(extra);
  io::add_data_dir(extra);
  const auto cands = io::data_dir_candidates();
  ASSERT_GE(cands.size(), 3u);
  EXPECT_EQ(cands.back(), extra);
  EXPECT_EQ(std::count(cands.begin(), cands.end(), extra), 1);
  // A folder that does not exist is skipped.
  EXPECT_NE(io::data_dir(), extra);
}
