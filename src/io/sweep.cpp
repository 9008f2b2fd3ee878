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
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>
#include <tuple>

#include "slung/io/atomic_file.hpp"
#include "slung/io/interrupt.hpp"
#include "slung/io/run.hpp"
#include "slung/io/run_folder.hpp"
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

std::string sweep_defect(const Metrics& m) {
  const auto get = [&](const char* k, double def) {
    const auto it = m.find(k);
    return it == m.end() ? def : it->second;
  };
  // By the coordinator's own limits, with 1 um (1 um/s) for rounding.
  if (get("ref_along_jump_m", 0.0) > 1e-6) return "reference_jump";
  if (get("mission_along_speed_max_mps", 0.0) >
      get("along_v_max_mps", std::numeric_limits<double>::infinity()) + 1e-6)
    return "speed_breach";
  return "none";
}

bool sweep_run_success(const SweepRun& run) {
  return run.ok && run.caught && run.abort_reason == "none" && run.defect == "none";
}

std::string sweep_failure(const SweepRun& run, const Metrics& m) {
  const auto get = [&](const char* k, double def) {
    const auto it = m.find(k);
    return it == m.end() ? def : it->second;
  };
  if (!run.ok) return "error";
  if (run.abort_reason != "none") return "failsafe";
  if (run.defect != "none") return run.defect;
  if (run.caught) return "none";
  if (get("weak_point_miss_count", 0.0) > 0.0) return "wing_only";
  if (get("miss_beside_m", -1.0) > 0.0) return "beside";
  return "miss_distance";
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
    run.interrupted = rr.interrupted;
    run.wall_time_s = rr.wall_time_s;
    run.abort_reason = rr.abort_reason;
    const auto get = [&](const char* k, double def) {
      const auto it = rr.metrics.find(k);
      return it == rr.metrics.end() ? def : it->second;
    };
    run.caught = get("caught_count", 0) > 0;
    run.ref_along_step_max_m = get("ref_along_step_max_m", 0.0);
    run.mission_along_speed_max_mps = get("mission_along_speed_max_mps", 0.0);
    run.defect = sweep_defect(rr.metrics);
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    run.start_lead_s = get("start_lead_s", nan);
    run.catch_net_along_m = get("catch_net_along_m", nan);
    run.catch_relative_speed_mps = get("catch_relative_speed_mps", nan);
    run.success = sweep_run_success(run);
    run.crossing_centre_distance_m = get("crossing_centre_distance_m", -1.0);
    run.uav1_peak_tension_n = get("uav1_peak_tension_n", 0.0);
    run.uav2_peak_tension_n = get("uav2_peak_tension_n", 0.0);
    run.catch_edge_distance_m = get("catch_edge_distance_m", 0.0);
    run.failure = sweep_failure(run, rr.metrics);
  } catch (const std::exception& e) {
    run.ok = false;
    run.error = e.what();
    run.failure = "error";
  }
  return run;
}

void tally(SweepResult& r) {
  const int n = static_cast<int>(r.runs.size());
  r.successes = 0;
  r.failures.clear();
  for (const SweepRun& x : r.runs) {
    r.successes += x.success ? 1 : 0;
    ++r.failures[x.failure];
  }
  r.success_rate = n > 0 ? static_cast<double>(r.successes) / n : 0.0;
  std::tie(r.wilson_low, r.wilson_high) = wilson_interval(r.successes, n);
}

namespace {

// per_run.jsonl's first line: the sweep as asked for, so --resume can run the rest.
json journal_header(const std::string& file, const std::vector<std::string>& overrides,
                    const SweepOptions& opt, int total) {
  return {{"sweep",
           {{"file", file},
            {"overrides", overrides},
            {"seeds_total", total},
            {"first_seed", opt.first_seed},
            {"shard", {{"index", opt.shard_index}, {"count", opt.shard_count}}},
            {"keep_runs", opt.keep_runs}}}};
}

// The journal: one JSON line per finished run, flushed at once (checked).
class Journal {
 public:
  Journal(const fs::path& p, bool append) : path_(p) {
    f_ = std::fopen(p.c_str(), append ? "a" : "w");
    if (!f_)
      throw std::runtime_error(
          fmt::format("cannot write {}: {}", short_path(p.string()), std::strerror(errno)));
  }
  ~Journal() {
    if (f_) std::fclose(f_);
  }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  // Empty, or the error.
  std::string line(const json& j) {
    const std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace) + "\n";
    if (std::fwrite(text.data(), 1, text.size(), f_) != text.size() || std::fflush(f_) != 0)
      return fmt::format("cannot write {}: {}", short_path(path_.string()),
                         std::strerror(errno ? errno : EIO));
    return {};
  }
  std::string close() {
    std::FILE* f = f_;
    f_ = nullptr;
    if (f && std::fclose(f) != 0)
      return fmt::format("cannot write {}: {}", short_path(path_.string()), std::strerror(errno));
    return {};
  }

 private:
  fs::path path_;
  std::FILE* f_ = nullptr;
};

}  // namespace

SweepResult run_sweep(const std::string& file, const std::vector<std::string>& overrides,
                      const SweepOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.seeds < 1 || opt.seeds > kMaxSeeds)
    throw std::invalid_argument(
        fmt::format("--seeds {}: must be from 1 to {} (for more, split the sweep with --shard I/K)",
                    opt.seeds, kMaxSeeds));
  if (opt.first_seed > kMaxSeed ||
      opt.first_seed + static_cast<std::uint64_t>(opt.seeds - 1) > kMaxSeed)
    throw std::invalid_argument(
        fmt::format("--first-seed {} with --seeds {}: the seeds must be from 0 to {}",
                    opt.first_seed, opt.seeds, kMaxSeed));
  if (opt.jobs < 0 || opt.jobs > kMaxJobs)
    throw std::invalid_argument(
        fmt::format("--jobs {}: must be from 1 to {} (0: one per core)", opt.jobs, kMaxJobs));
  const int total = opt.seeds;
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
  res.file = file;
  res.keep_runs = opt.keep_runs;
  const int n = end - begin;
  std::vector<SweepRun> runs(static_cast<std::size_t>(n));
  std::vector<char> have(static_cast<std::size_t>(n), 0);
  // A resumed sweep: the runs already done keep their place.
  for (const SweepRun& r : opt.completed) {
    const long long i = static_cast<long long>(r.seed) - static_cast<long long>(opt.first_seed) -
                        static_cast<long long>(begin);
    if (i < 0 || i >= n) continue;
    runs[static_cast<std::size_t>(i)] = r;
    have[static_cast<std::size_t>(i)] = 1;
  }
  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::thread::hardware_concurrency());
  jobs = std::max(1, std::min(jobs, std::max(n, 1)));
  res.jobs = jobs;
  // The folder: locked for the sweep; a fresh sweep clears an earlier one's files.
  std::optional<RunFolderLock> lock;
  std::unique_ptr<Journal> journal;
  if (!opt.out_dir.empty()) {
    lock.emplace(opt.out_dir);
    if (!opt.resume) lock->clear(sweep_outputs());
    const fs::path jp = fs::path(opt.out_dir) / "per_run.jsonl";
    journal = std::make_unique<Journal>(jp, opt.resume);
    // A journal without its first line is no journal: it goes.
    if (!opt.resume)
      if (const std::string e = journal->line(journal_header(file, overrides, opt, total));
          !e.empty()) {
        journal.reset();
        std::error_code ec;
        fs::remove(jp, ec);
        throw std::runtime_error(e);
      }
  }
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> stop_all{false};
  for (char h : have) done += h;
  res.resumed = done;
  std::mutex io_mutex;
  std::string write_error;
  const bool tty = opt.progress && isatty(STDERR_FILENO);
  auto last_line = std::chrono::steady_clock::now();
  const auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      if (stop_all || interrupt_signal() != 0) break;
      const auto ui = static_cast<std::size_t>(i);
      if (have[ui]) continue;
      const std::uint64_t seed = opt.first_seed + static_cast<std::uint64_t>(begin + i);
      SweepRun r = run_sweep_seed(file, overrides, seed, opt.keep_runs, opt.out_dir);
      if (r.interrupted) break;  // cut short: not a result
      std::lock_guard<std::mutex> lock_io(io_mutex);
      runs[ui] = std::move(r);
      have[ui] = 1;
      if (journal)
        if (std::string e = journal->line(sweep_run_json(runs[ui])); !e.empty()) {
          write_error = std::move(e);
          stop_all = true;
        }
      const int d = ++done;
      if (tty) {
        std::fprintf(stderr, "\rsweep: %d/%d runs", d, n);
        if (d == n) std::fputc('\n', stderr);
        std::fflush(stderr);
      } else if (opt.progress &&
                 std::chrono::steady_clock::now() - last_line >= std::chrono::seconds(10)) {
        last_line = std::chrono::steady_clock::now();
        std::fprintf(stderr, "sweep: %d/%d runs\n", d, n);
      }
    }
  };
  // Workers; one that cannot be started stops the others after their current run.
  std::vector<std::thread> pool;
  std::string thread_error;
  for (int j = 0; j < jobs; ++j) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error& e) {
      thread_error =
          fmt::format("cannot start worker thread {} of {} ({})", j + 1, jobs, e.code().message());
      stop_all = true;
      break;
    }
  }
  for (std::thread& th : pool) th.join();
  if (tty && done < n) std::fputc('\n', stderr);
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (have[i]) res.runs.push_back(std::move(runs[i]));
  res.complete = static_cast<int>(res.runs.size()) == n;
  res.interrupted = res.complete ? 0 : interrupt_signal();
  tally(res);
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (journal) {
    if (std::string e = journal->close(); !e.empty() && write_error.empty()) write_error = e;
  }
  if (!write_error.empty()) throw std::runtime_error(write_error);
  if (!opt.out_dir.empty()) {
    write_sweep_json(res, opt.out_dir);
    // Complete: sweep.json holds every run, the journal goes.
    std::error_code ec;
    if (res.complete) fs::remove(fs::path(opt.out_dir) / "per_run.jsonl", ec);
  }
  if (!thread_error.empty())
    throw std::runtime_error(
        opt.out_dir.empty()
            ? thread_error
            : fmt::format("{}; the {} runs done are in {}: finish with slung sweep --resume {}",
                          thread_error, res.runs.size(), short_path(opt.out_dir),
                          short_path(opt.out_dir)));
  return res;
}

SweepResume load_sweep_resume(const std::string& dir) {
  const fs::path jp = fs::path(dir) / "per_run.jsonl", sp = fs::path(dir) / "sweep.json";
  SweepResume r;
  r.options.resume = true;
  r.options.out_dir = dir;
  std::error_code ec;
  const auto header = [&](const json& h, const std::string& where) {
    try {
      r.file = h.at("file").get<std::string>();
      r.overrides = h.at("overrides").get<std::vector<std::string>>();
      r.options.seeds = h.at("seeds_total").get<int>();
      r.options.first_seed = h.at("first_seed").get<std::uint64_t>();
      r.options.shard_index = h.at("shard").at("index").get<int>();
      r.options.shard_count = h.at("shard").at("count").get<int>();
      r.options.keep_runs = h.at("keep_runs").get<bool>();
    } catch (const json::exception& e) {
      throw MergeError(fmt::format("{}: not a sweep to resume ({})", where, e.what()));
    }
  };
  if (fs::exists(jp, ec)) {
    std::ifstream in(jp);
    if (!in) throw MergeError(fmt::format("cannot read {}", short_path(jp.string())));
    std::string line;
    int no = 0;
    while (std::getline(in, line)) {
      ++no;
      const std::string where = fmt::format("{}:{}", short_path(jp.string()), no);
      json j;
      try {
        j = json::parse(line);
      } catch (const json::exception&) {
        // A line cut by a crash at the end: that run is done again.
        if (in.peek() == EOF) break;
        throw MergeError(where + ": malformed line");
      }
      if (no == 1) {
        if (!j.contains("sweep")) throw MergeError(where + ": not a sweep journal");
        header(j.at("sweep"), where);
        continue;
      }
      try {
        r.options.completed.push_back(sweep_run_from_json(j));
      } catch (const json::exception& e) {
        throw MergeError(fmt::format("{}: not a run ({})", where, e.what()));
      }
    }
    if (no == 0) throw MergeError(short_path(jp.string()) + ": empty");
    return r;
  }
  std::ifstream in(sp);
  if (!in)
    throw MergeError(fmt::format("{}: no sweep to resume there (no per_run.jsonl or sweep.json)",
                                 short_path(dir)));
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::exception&) {
    throw MergeError(short_path(sp.string()) + ": malformed JSON");
  }
  if (j.value("complete", true))
    throw MergeError(
        fmt::format("{}: the sweep is complete: nothing to resume", short_path(sp.string())));
  if (!j.contains("resume")) throw MergeError(short_path(sp.string()) + ": not a sweep to resume");
  header(j.at("resume"), short_path(sp.string()));
  for (const SweepRun& x : sweep_from_json(j).runs) r.options.completed.push_back(x);
  return r;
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
      {"defect", x.defect},
      {"failure", x.failure},
      {"ref_along_step_max_m", x.ref_along_step_max_m},
      {"mission_along_speed_max_mps", x.mission_along_speed_max_mps},
      {"start_lead_s", std::isfinite(x.start_lead_s) ? json(x.start_lead_s) : json(nullptr)},
      {"catch_net_along_m",
       std::isfinite(x.catch_net_along_m) ? json(x.catch_net_along_m) : json(nullptr)},
      {"catch_relative_speed_mps", std::isfinite(x.catch_relative_speed_mps)
                                       ? json(x.catch_relative_speed_mps)
                                       : json(nullptr)},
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
  // Journals written before issue 14.1 have no defect fields.
  if (const auto it = j.find("defect"); it != j.end()) x.defect = it->get<std::string>();
  // Journals written before issue 14.6 have no failure: derived from what they have.
  if (const auto it = j.find("failure"); it != j.end())
    x.failure = it->get<std::string>();
  else
    x.failure = sweep_failure(x, {});
  if (const auto it = j.find("ref_along_step_max_m"); it != j.end())
    x.ref_along_step_max_m = number_or(*it, 0.0);
  if (const auto it = j.find("mission_along_speed_max_mps"); it != j.end())
    x.mission_along_speed_max_mps = number_or(*it, 0.0);
  for (const auto& [key, field] :
       {std::pair{"start_lead_s", &x.start_lead_s},
        std::pair{"catch_net_along_m", &x.catch_net_along_m},
        std::pair{"catch_relative_speed_mps", &x.catch_relative_speed_mps}})
    if (const auto it = j.find(key); it != j.end()) *field = number_or(*it, nan);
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
  j["success"] = "caught, no abort and no defect";
  j["failures"] = r.failures;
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
  // An interrupted sweep says so, and what --resume needs; a resumed one, how many it reused.
  j["complete"] = r.complete;
  if (r.resumed > 0) j["resumed_runs"] = r.resumed;
  if (!r.complete) {
    const auto [first, last] = shard_range(r.seeds_total, r.shard_index, r.shard_count);
    j["missing_runs"] = last - first - static_cast<int>(r.runs.size());
    if (r.interrupted) j["signal"] = signal_name(r.interrupted);
    j["resume"] = {{"file", r.file},
                   {"overrides", r.overrides},
                   {"seeds_total", r.seeds_total},
                   {"first_seed", r.first_seed},
                   {"shard", {{"index", r.shard_index}, {"count", r.shard_count}}},
                   {"keep_runs", r.keep_runs}};
  }
  return j;
}

std::string sweep_json(const SweepResult& r) {
  return sweep_json_object(r).dump(2, ' ', false, json::error_handler_t::replace) + "\n";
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
  r.complete = j.value("complete", true);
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
    if (!parts.back().complete)
      throw MergeError(
          fmt::format("{}: the sweep was interrupted (\"complete\": false): finish it "
                      "with slung sweep --resume {}",
                      p.string(), d));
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
