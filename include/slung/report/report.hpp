// `slung report`: one self-contained offline HTML file (viewer, styles and run data inlined)
// from run folders (../shared/design/LOGS.md). The viewer is web/, bundled by the CMake build
// (web/build.mjs) into share/slung/report-template.html of the build tree and of an installed
// prefix; the data goes where the template has the placeholder kDataPlaceholder.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "slung/io/data_dir.hpp"

namespace slung::report {

// Rows per run kept for the plots and the replay; longer logs keep every k-th row and the last.
inline constexpr std::size_t kMaxRows = 5000;

// Embedded values are rounded to this fraction of each column's largest magnitude (time: finer).
inline constexpr double kResolution = 1e-6;
inline constexpr double kTimeResolution = 1e-10;

inline constexpr const char* kDataPlaceholder = "/*__SLUNG_DATA__*/null";

// The template: $SLUNG_REPORT_TEMPLATE if set, else report-template.html in the data folder
// (io::report_template_path(), slung/io/data_dir.hpp); empty when neither is found.
std::string template_path();

// Reads each run folder (log.csv and summary.json required, scenario.yaml optional) and writes
// out_file (temporary name, then rename; missing parent folders are created).
// Returns 0 on success, 2 for bad input (a folder without log.csv/summary.json, an unreadable
// log, a missing template) and 1 when the file cannot be written; error says why.
int write_report(const std::vector<std::string>& run_dirs, const std::string& out_file,
                 std::string& error);

}  // namespace slung::report
