#include "slung/io/sweep.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include "slung/io/atomic_file.hpp"
#include "slung/io/run.hpp"
#include "slung/scenario/scenario.hpp"

namespace slung::io {

namespace fs = std::filesystem;
using nlohmann::json;

std::pair<double, double> wilson_interval(int k, int n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(k) / nn, z2 = z * z;
  const double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
  const double half = z * std::sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn)) / (1 + z2 / nn);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::pair<int, int> shard_range(int n, int index, int count) {
  if (count < 1 || index < 1 || index > count)
    throw std::invalid_argument(fmt::format("shard {}/{}: need 1 <= I <= K", index, count));
  n = std::max(0, n);
  const auto at = [&](long long i) { return static_cast<int>(i * n / count); };
  return {at(index - 1), at(index)};
}

std::pair<int, int> parse_shard(const std::string& text) {
  const auto number = [](const std::string& s, long long& v) {
    if (s.empty() || s.size() > 9 ||
        !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return false;
    v = std::stoll(s);
    return true;
  };
  const std::size_t slash = text.find('/');
  long long i = 0, k = 0;
  if (slash == std::string::npos || !number(text.substr(0, slash), i) ||
      !number(text.substr(slash + 1), k))
    throw std::invalid_argument(
        fmt::format("--shard '{}': expected I/K, shard I (from 1) of K, e.g. 2/8", text));
  if (k < 1)
    throw std::invalid_argument(fmt::format("--shard {}: the count K must be at least 1", text));
  if (i < 1 || i > k)
    throw std::invalid_argument(
        fmt::format("--shard {}: the shard I must be from 1 to {} (got {})", text, k, i));
  return {static_cast<int>(i), static_cast<int>(k)};
}

SweepRun run_sweep_seed(const std::string& file, const std::vector<std::string>& overrides,
                        std::uint64_t seed, bool keep_run, const std::string& out_dir) {
  SweepRun run;
  run.seed = seed;
  try {
    const scenario::Scenario sc =
        scenario::load_scenario(file, overrides, static_cast<long long>(seed));
    RunOptions ro;
    ro.write_files = keep_run && !out_dir.empty();
    char name[32];
    std::snprintf(name, sizeof name, "seed_%04llu", static_cast<unsigned long long>(seed));
    ro.out_dir = (fs::path(out_dir.empty() ? "." : out_dir) / name).string();
    const RunResult rr = run_scenario(sc, ro);
    run.ok = rr.ok;
    run.error = rr.error;
    run.wall_time_s = rr.wall_time_s;
    run.abort_reason = rr.abort_reason;
    const auto get = [&](const char* k, double def) {
      const auto it = rr.metrics.find(k);
      return it == rr.metrics.end() ? def : it->second;
    };
    run.caught = get("caught_count", 0) > 0;
    run.success = rr.ok && run.caught && run.abort_reason == "none";
    run.crossing_centre_distance_m = get("crossing_centre_distance_m", -1.0);
    run.uav1_peak_tension_n = get("uav1_peak_tension_n", 0.0);
    run.uav2_peak_tension_n = get("uav2_peak_tension_n", 0.0);
    run.catch_edge_distance_m = get("catch_edge_distance_m", 0.0);
  } catch (const std::exception& e) {
    run.ok = false;
    run.error = e.what();
  }
  return run;
}

void tally(SweepResult& r) {
  const int n = static_cast<int>(r.runs.size());
  r.successes = 0;
  for (const SweepRun& x : r.runs) r.successes += x.success ? 1 : 0;
  r.success_rate = n > 0 ? static_cast<double>(r.successes) / n : 0.0;
  std::tie(r.wilson_low, r.wilson_high) = wilson_interval(r.successes, n);
}

SweepResult run_sweep(const std::string& file, const std::vector<std::string>& overrides,
                      const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const int total = std::max(0, opt.seeds);
  const auto [begin, end] = shard_range(total, opt.shard_index, opt.shard_count);
  // Parse once up front so bad input fails before any thread starts.
  const scenario::Scenario first =
      scenario::load_scenario(file, overrides, static_cast<long long>(opt.first_seed));
  SweepResult res;
  res.scenario = first.name;
  res.overrides = overrides;
  res.shard_index = opt.shard_index;
  res.shard_count = opt.shard_count;
  res.seeds_total = total;
  res.first_seed = opt.first_seed;
  const int n = end - begin;
  res.runs.resize(static_cast<std::size_t>(n));
  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::max(1, std::min(jobs, std::max(n, 1)));
  res.jobs = jobs;
  if (!opt.out_dir.empty()) fs::create_directories(opt.out_dir);
  std::atomic<int> next{0}, done{0};
  std::mutex io_mutex;
  const bool tty = opt.progress && isatty(STDERR_FILENO);
  const auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      const std::uint64_t seed = opt.first_seed + static_cast<std::uint64_t>(begin + i);
      res.runs[static_cast<std::size_t>(i)] =
          run_sweep_seed(file, overrides, seed, opt.keep_runs, opt.out_dir);
      const int d = ++done;
      if (tty) {
        std::lock_guard<std::mutex> lock(io_mutex);
        std::fprintf(stderr, "\rsweep: %d/%d runs", d, n);
        if (d == n) std::fputc('\n', stderr);
        std::fflush(stderr);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs; ++j) pool.emplace_back(worker);
  for (std::thread& th : pool) th.join();
  tally(res);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!opt.out_dir.empty()) write_sweep_json(res, opt.out_dir);
  return res;
}

namespace {

// A number that JSON may hold as null (nlohmann writes NaN and infinities as null).
double number_or(const json& v, double if_null) {
  return v.is_null() ? if_null : v.get<double>();
}

// caught/success are written as 0/1; accept true/false as well.
bool flag(const json& v) {
  return v.is_boolean() ? v.get<bool>() : v.get<long long>() != 0;
}

}  // namespace

json sweep_run_json(const SweepRun& x) {
  json e = {
      {"seed", x.seed},
      {"ok", x.ok},
      {"caught", x.caught ? 1 : 0},
      {"success", x.success ? 1 : 0},
      {"miss_distance_m",
       x.crossing_centre_distance_m >= 0 ? json(x.crossing_centre_distance_m) : json(nullptr)},
      {"catch_edge_distance_m", x.caught ? json(x.catch_edge_distance_m) : json(nullptr)},
      {"uav1_peak_tension_n", x.uav1_peak_tension_n},
      {"uav2_peak_tension_n", x.uav2_peak_tension_n},
      {"abort_reason", x.abort_reason},
      {"wall_time_s", x.wall_time_s}};
  if (!x.ok) e["error"] = x.error;
  return e;
}

SweepRun sweep_run_from_json(const json& j) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  SweepRun x;
  x.seed = j.at("seed").get<std::uint64_t>();
  x.ok = j.at("ok").get<bool>();
  if (const auto it = j.find("error"); it != j.end()) x.error = it->get<std::string>();
  x.caught = flag(j.at("caught"));
  x.success = flag(j.at("success"));
  x.crossing_centre_distance_m = number_or(j.at("miss_distance_m"), -1.0);
  x.catch_edge_distance_m = number_or(j.at("catch_edge_distance_m"), 0.0);
  x.uav1_peak_tension_n = number_or(j.at("uav1_peak_tension_n"), nan);
  x.uav2_peak_tension_n = number_or(j.at("uav2_peak_tension_n"), nan);
  x.abort_reason = j.at("abort_reason").get<std::string>();
  x.wall_time_s = number_or(j.at("wall_time_s"), nan);
  return x;
}

json sweep_json_object(const SweepResult& r) {
  json j;
  j["scenario"] = r.scenario;
  j["runs"] = r.runs.size();
  j["successes"] = r.successes;
  j["success_rate"] = r.success_rate;
  j["success_rate_ci95"] = {r.wilson_low, r.wilson_high};
  j["interval"] = "Wilson score, 95 %";
  j["success"] = "caught and no abort";
  j["jobs"] = r.jobs;
  j["wall_time_s"] = r.wall_time_s;
  j["overrides"] = r.overrides;
  j["shard"] = {{"index", r.shard_index},
                {"count", r.shard_count},
                {"seeds_total", r.seeds_total},
                {"first_seed", r.first_seed}};
  json runs = json::array();
  for (const SweepRun& x : r.runs) runs.push_back(sweep_run_json(x));
  j["per_run"] = runs;
  return j;
}

std::string sweep_json(const SweepResult& r) {
  return sweep_json_object(r).dump(2) + "\n";
}

SweepResult sweep_from_json(const json& j) {
  SweepResult r;
  r.scenario = j.at("scenario").get<std::string>();
  for (const json& e : j.at("per_run")) r.runs.push_back(sweep_run_from_json(e));
  r.jobs = j.at("jobs").get<int>();
  r.wall_time_s = j.at("wall_time_s").get<double>();
  if (const auto it = j.find("overrides"); it != j.end())
    r.overrides = it->get<std::vector<std::string>>();
  r.seeds_total = static_cast<int>(r.runs.size());
  r.first_seed = r.runs.empty() ? 1 : r.runs.front().seed;
  if (const auto it = j.find("shard"); it != j.end()) {
    r.shard_index = it->at("index").get<int>();
    r.shard_count = it->at("count").get<int>();
    r.seeds_total = it->at("seeds_total").get<int>();
    r.first_seed = it->at("first_seed").get<std::uint64_t>();
  }
  tally(r);
  return r;
}

void write_sweep_json(const SweepResult& r, const std::string& dir) {
  const fs::path d = dir.empty() ? fs::path(".") : fs::path(dir);
  std::error_code ec;
  fs::create_directories(d, ec);
  if (ec) throw std::runtime_error("cannot create " + d.string() + ": " + ec.message());
  write_text_file(d / "sweep.json", sweep_json(r));
}

namespace {

std::string shard_name(int i, int k) {
  return fmt::format("{}/{}", i, k);
}

std::string list_text(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json(v[i]).dump();
  return s + "]";
}

}  // namespace

SweepResult merge_sweeps(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw MergeError("no shard folders given");
  std::vector<SweepResult> parts;
  for (const std::string& d : dirs) {
    const fs::path p = fs::path(d) / "sweep.json";
    std::ifstream f(p);
    if (!f) throw MergeError(fmt::format("no sweep.json in {} (cannot read {})", d, p.string()));
    std::stringstream ss;
    ss << f.rdbuf();
    json j;
    try {
      j = json::parse(ss.str());
    } catch (const json::exception& e) {
      throw MergeError(fmt::format("{}: malformed JSON ({})", p.string(), e.what()));
    }
    try {
      parts.push_back(sweep_from_json(j));
    } catch (const json::exception& e) {
      throw MergeError(fmt::format("{}: not a sweep.json ({})", p.string(), e.what()));
    }
  }
  // One sweep: the first folder's case, and every other folder's the same.
  const SweepResult& a = parts.front();
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const SweepResult& b = parts[k];
    const auto differ = [&](const char* what, const std::string& va, const std::string& vb) {
      throw MergeError(fmt::format("{}: {} in {}, {} in {}", what, va, dirs[0], vb, dirs[k]));
    };
    if (b.scenario != a.scenario)
      differ("scenario differs", json(a.scenario).dump(), json(b.scenario).dump());
    if (b.overrides != a.overrides)
      differ("overrides differ", list_text(a.overrides), list_text(b.overrides));
    if (b.shard_count != a.shard_count)
      differ("shard count differs", std::to_string(a.shard_count), std::to_string(b.shard_count));
    if (b.seeds_total != a.seeds_total)
      differ("seeds_total differs", std::to_string(a.seeds_total), std::to_string(b.seeds_total));
    if (b.first_seed != a.first_seed)
      differ("first_seed differs", std::to_string(a.first_seed), std::to_string(b.first_seed));
  }
  const int count = a.shard_count;
  // Each shard 1..K exactly once.
  std::map<int, std::size_t> by_index;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const int i = parts[k].shard_index;
    if (count < 1 || i < 1 || i > count)
      throw MergeError(fmt::format("{}: shard {} is not between 1/{} and {}/{}", dirs[k],
                                   shard_name(i, count), count, count, count));
    const auto [it, fresh] = by_index.emplace(i, k);
    if (!fresh)
      throw MergeError(fmt::format("shard {} given twice ({}, {})", shard_name(i, count),
                                   dirs[it->second], dirs[k]));
  }
  if (static_cast<int>(by_index.size()) != count) {
    std::string missing, have;
    for (int i = 1; i <= count; ++i) {
      std::string& to = by_index.count(i) ? have : missing;
      to += (to.empty() ? "" : ", ") + shard_name(i, count);
    }
    throw MergeError(fmt::format("missing shards {} (have {})", missing, have));
  }
  // No seed twice, and every shard holding exactly its slice.
  std::map<std::uint64_t, std::size_t> seen;
  for (std::size_t k = 0; k < parts.size(); ++k)
    for (const SweepRun& x : parts[k].runs) {
      const auto [it, fresh] = seen.emplace(x.seed, k);
      if (!fresh)
        throw MergeError(
            fmt::format("seed {} appears twice ({}, {})", x.seed, dirs[it->second], dirs[k]));
    }
  SweepResult res;
  res.scenario = a.scenario;
  res.overrides = a.overrides;
  res.seeds_total = a.seeds_total;
  res.first_seed = a.first_seed;
  res.wall_time_s = 0.0;
  res.jobs = 1;
  for (const auto& [i, k] : by_index) {
    const SweepResult& p = parts[k];
    const auto [begin, end] = shard_range(a.seeds_total, i, count);
    std::vector<std::uint64_t> want, got;
    for (int s = begin; s < end; ++s) want.push_back(a.first_seed + static_cast<std::uint64_t>(s));
    for (const SweepRun& x : p.runs) got.push_back(x.seed);
    std::sort(got.begin(), got.end());
    if (got != want) {
      const std::string should =
          want.empty()
              ? "no seed"
              : fmt::format("seed{} {}", want.size() == 1 ? "" : "s",
                            want.size() == 1 ? std::to_string(want.front())
                                             : fmt::format("{}-{}", want.front(), want.back()));
      throw MergeError(fmt::format("{}: shard {} should hold {}, holds {} run{}", dirs[k],
                                   shard_name(i, count), should, got.size(),
                                   got.size() == 1 ? "" : "s"));
    }
    res.runs.insert(res.runs.end(), p.runs.begin(), p.runs.end());
    res.wall_time_s += p.wall_time_s;
    res.jobs = std::max(res.jobs, p.jobs);
  }
  std::stable_sort(res.runs.begin(), res.runs.end(),
                   [](const SweepRun& x, const SweepRun& y) { return x.seed < y.seed; });
  tally(res);
  return res;
}

}  // namespace slung::io
