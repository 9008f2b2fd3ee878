#include "slung/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "slung/io/atomic_file.hpp"
#include "slung/io/log_csv.hpp"

namespace slung::report {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Bad input (exit code 2), as opposed to a failure to write the output (1).
using InputError = std::runtime_error;

std::string read_text(const fs::path& p) {
  return io::read_file_text(p);
}

using Log = io::LogTable;

Log read_log(const fs::path& file, std::size_t max_rows) {
  return io::read_log_csv(file, max_rows);
}

// One column, compactly: {"e":E,"d":[...]} where value i = (d[0] + ... + d[i]) * 10^E and
// null marks NaN or infinity. 10^E is at most rel times the column's largest magnitude, so the
// rounding error is below rel relative to that magnitude; smooth signals give short deltas.
void append_column(std::string& out, const std::vector<double>& v, double rel) {
  double big = 0;
  for (const double x : v)
    if (std::isfinite(x)) big = std::max(big, std::abs(x));
  // Clamped as a double: log10 of an underflowed product is -inf.
  const int e =
      big > 0 ? static_cast<int>(std::clamp(std::floor(std::log10(big * rel)), -300.0, 300.0)) : 0;
  const double scale = std::pow(10.0, -e);
  fmt::format_to(std::back_inserter(out), R"({{"e":{},"d":[)", e);
  long long prev = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    if (!std::isfinite(v[i])) {
      out += "null";
      continue;
    }
    const long long q = std::llround(v[i] * scale);
    fmt::format_to(std::back_inserter(out), "{}", q - prev);
    prev = q;
  }
  out += "]}";
}

std::string dump(const json& j) {
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

void append_run(std::string& out, const std::string& dir) {
  const fs::path d(dir);
  if (!fs::is_directory(d)) throw InputError(fmt::format("{}: not a run folder", dir));
  for (const char* f : {"log.csv", "summary.json"}) {
    if (!fs::is_regular_file(d / f))
      throw InputError(fmt::format("{}: no {} (is this a slung run folder?)", dir, f));
  }
  json summary;
  try {
    summary = json::parse(read_text(d / "summary.json"));
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}/summary.json: {}", dir, e.what()));
  }
  if (!summary.is_object()) throw InputError(fmt::format("{}/summary.json: not an object", dir));
  const Log log = read_log(d / "log.csv", kMaxRows);
  std::string yaml;
  if (fs::is_regular_file(d / "scenario.yaml")) yaml = read_text(d / "scenario.yaml");

  out += fmt::format(R"({{"dir":{},"summary":{},"scenario_yaml":{},)", dump(dir), dump(summary),
                     dump(yaml));
  out +=
      fmt::format(R"("rows_total":{},"rows":{},"stride":{},"columns":{},"data":[)", log.rows_total,
                  log.data.empty() ? 0 : log.data[0].size(), log.stride, dump(log.columns));
  for (std::size_t c = 0; c < log.data.size(); ++c) {
    if (c) out += ',';
    // Time keeps more digits: runs are aligned on it and steps must stay distinct.
    append_column(out, log.data[c], c == 0 ? kTimeResolution : kResolution);
  }
  out += "]}";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

std::string template_path() {
  return io::report_template_path();
}

int write_report(const std::vector<std::string>& run_dirs, const std::string& out_file,
                 std::string& error) {
  std::string html;
  try {
    if (run_dirs.empty()) throw InputError("no run folders given");
    const std::string tpl = template_path();
    if (tpl.empty())
      throw InputError(
          fmt::format("no report template: no data folder share/slung found (looked in {}); set "
                      "SLUNG_REPORT_TEMPLATE",
                      io::data_dir_candidates_text()));
    if (!fs::is_regular_file(tpl))
      throw InputError(
          fmt::format("report template {} not found (the CMake build writes "
                      "share/slung/report-template.html beside build/slung, and installs it "
                      "to PREFIX/share/slung); or point SLUNG_REPORT_TEMPLATE at one",
                      tpl));
    const std::string templ = read_text(tpl);
    const std::size_t at = templ.find(kDataPlaceholder);
    if (at == std::string::npos)
      throw InputError(fmt::format("{}: no data placeholder; rebuild it (web/build.mjs)", tpl));

    std::string data =
        fmt::format(R"({{"format":1,"generator":"slung report","created_utc":"{}","max_rows":{},)"
                    R"("resolution":{},"runs":[)",
                    utc_now(), kMaxRows, kResolution);
    for (std::size_t i = 0; i < run_dirs.size(); ++i) {
      if (i) data += ',';
      append_run(data, run_dirs[i]);
    }
    data += "]}";

    // '<' only occurs inside JSON strings; escaping it keeps "</script>" out of the page.
    html.reserve(templ.size() + data.size() + data.size() / 64);
    html.append(templ, 0, at);
    for (const char ch : data) {
      if (ch == '<')
        html += "\\u003c";
      else
        html += ch;
    }
    html.append(templ, at + std::string_view(kDataPlaceholder).size());
  } catch (const std::exception& e) {
    error = e.what();
    return 2;
  }

  const fs::path out(out_file);
  try {
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    io::write_text_file(out, html);
  } catch (const std::exception& e) {
    error = e.what();
    return 1;
  }
  return 0;
}

}  // namespace slung::report
