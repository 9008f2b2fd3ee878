// Seeded Monte-Carlo sweeps of one scenario: N runs with seeds first_seed .. first_seed + N - 1
// (the seed changes gusts/turbulence, the fixed-wing's GPS error, sensor noise), in parallel on
// J std::thread workers; results are stored by seed index, so the output does not depend on J.
//
// A sweep can be cut into K shards (one per cluster job, docs/cluster.md): shard I of K runs the
// seed indices [floor((I-1)N/K), floor(I N/K)); merge_sweeps() joins the shards' sweep.json into
// the one the unsharded sweep writes. run_sweep_seed(), tally() and the per-run JSON are the
// pieces for front ends that gather runs themselves.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace slung::io {

struct SweepRun {
  std::uint64_t seed = 0;
  bool ok = false;
  std::string error;
  bool caught = false;
  bool success = false;  // caught, not aborted, and no defect
  // The coordinator's reference misbehaved (issue 14.1): "none", "reference_jump" (ref.along
  // moved more than v_max allows between two log rows) or "speed_breach" (the commanded
  // along-track speed above coordinator.v_max). Old journals without it read as "none".
  std::string defect = "none";
  double ref_along_step_max_m = 0.0, mission_along_speed_max_mps = 0.0;
  // s, truth time to impact when the start profile began (NaN: never started; null in JSON);
  // m and m/s, where along the runway the net caught and the fixed-wing's speed relative to it
  // (NaN without a catch). Absent in old journals: NaN.
  double start_lead_s = std::numeric_limits<double>::quiet_NaN();
  double catch_net_along_m = std::numeric_limits<double>::quiet_NaN();
  double catch_relative_speed_mps = std::numeric_limits<double>::quiet_NaN();
  double crossing_centre_distance_m = -1.0;  // first crossing's distance from the net centre
  double uav1_peak_tension_n = 0.0, uav2_peak_tension_n = 0.0;
  double catch_edge_distance_m = 0.0;
  std::string abort_reason = "none";
  // Why the run is not a success (sweep_failure): "none", "error", "failsafe" (abort_reason
  // says which), "reference_jump" / "speed_breach" (the defect), "wing_only" (the nose crossed
  // at the net's free side edge: issue 14.6's weak point), "beside" (passed beside the net),
  // "miss_distance" (over or under it, or no crossing). Old journals: derived from the rest.
  std::string failure = "none";
  double wall_time_s = 0.0;
  int interrupted = 0;  // the run was cut by this signal (io/interrupt.hpp): not a result
};

struct SweepOptions {
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int jobs = 0;            // 0: std::thread::hardware_concurrency()
  std::string out_dir;     // DIR/sweep.json (empty: nothing written)
  bool keep_runs = false;  // also write every run's folder DIR/seed_NNNN
  bool progress = false;   // progress on stderr when it is a terminal
  int shard_index = 1;     // run only shard shard_index (1-based) of shard_count
  int shard_count = 1;
  // Runs already done (a resumed sweep, load_sweep_resume()): not run again, kept as they are.
  std::vector<SweepRun> completed;
  bool resume = false;  // out_dir holds an interrupted sweep: keep its files
};

struct SweepResult {
  std::string scenario;
  std::vector<SweepRun> runs;
  int successes = 0;
  double success_rate = 0.0;
  double wilson_low = 0.0, wilson_high = 0.0;  // 95 % Wilson score interval
  double wall_time_s = 0.0;
  int jobs = 1;
  // What was asked for: the --set overrides and the shard (1 of 1 when unsharded) of the
  // seeds_total seeds from first_seed.
  std::vector<std::string> overrides;
  int shard_index = 1, shard_count = 1;
  int seeds_total = 0;
  std::uint64_t first_seed = 1;
  // false: interrupted (SIGINT / SIGTERM) with only `runs` done; `slung sweep --resume DIR`
  // completes it. The scenario file and keep_runs are kept for that.
  bool complete = true;
  int interrupted = 0;  // the signal
  std::string file;
  bool keep_runs = false;
  int resumed = 0;                      // runs taken from the interrupted sweep (not run again)
  std::map<std::string, int> failures;  // SweepRun::failure -> runs (success: "none")
};

// What `slung sweep --resume DIR` needs: the sweep as it was asked for and the runs it finished.
struct SweepResume {
  std::string file;
  std::vector<std::string> overrides;
  SweepOptions options;  // seeds, first_seed, shard, keep_runs, completed, resume = true
};

// Reads DIR/per_run.jsonl (the journal each finished run is appended to) or, when the sweep
// ended cleanly but incomplete, DIR/sweep.json; throws MergeError naming the file when there is
// no sweep to resume there, it is complete, or a file is malformed.
SweepResume load_sweep_resume(const std::string& dir);

// Bounds of the command line (checked in run_sweep too).
inline constexpr int kMaxSeeds = 1000000;  // per sweep or shard; more: --shard
inline constexpr int kMaxJobs = 256;
inline constexpr std::uint64_t kMaxSeed = 2147483647;  // sim.seed's range

// Wilson score interval for k successes in n trials (z = 1.96: 95 %).
std::pair<double, double> wilson_interval(int k, int n, double z = 1.96);

// The seed indices [first, second) of shard index (1-based) of count over n seeds:
// [floor((index-1) n / count), floor(index n / count)). Throws std::invalid_argument unless
// 1 <= index <= count.
std::pair<int, int> shard_range(int n, int index, int count);

// "I/K" (as in --shard $SLURM_ARRAY_TASK_ID/K) -> {I, K}; throws std::invalid_argument with a
// one-line message unless it is two decimal numbers with 1 <= I <= K.
std::pair<int, int> parse_shard(const std::string& text);

// One seed of a sweep, as one worker runs it: loads the scenario with that seed, runs it
// (writing out_dir/seed_NNNN only when keep_run and out_dir is not empty) and fills the SweepRun;
// an exception becomes ok = false with its message in error.
SweepRun run_sweep_seed(const std::string& file, const std::vector<std::string>& overrides,
                        std::uint64_t seed, bool keep_run = false, const std::string& out_dir = "");

// Recomputes r.successes, r.success_rate and the Wilson interval from r.runs.
void tally(SweepResult& r);

// Runs the sweep, or its shard (throws ScenarioError on bad input and std::invalid_argument on
// a bad shard or out-of-range seeds, OutputPathError when out_dir is held by another process,
// before any run starts); writes out_dir/sweep.json when out_dir is not empty, appending each
// finished run to out_dir/per_run.jsonl as it comes (removed when the sweep completes). On
// SIGINT / SIGTERM the workers stop, and sweep.json holds the runs done with "complete": false.
// A worker thread that cannot be started stops the sweep the same way, then throws
// std::runtime_error saying so.
SweepResult run_sweep(const std::string& file, const std::vector<std::string>& overrides,
                      const SweepOptions& opt);

// A run's defect from its metrics (SweepRun::defect): "reference_jump" when ref_along_jump_m
// (the change of ref.along beyond v_max times the time between rows) is above 1 um,
// "speed_breach" when mission_along_speed_max_mps is above along_v_max_mps, else "none".
std::string sweep_defect(const std::map<std::string, double>& metrics);

// Whether a run counts as a success in the sweep's rate: it ran to the end (ok), the fixed-wing
// was caught, nothing aborted and the reference had no defect (issue 14.1).
bool sweep_run_success(const SweepRun& run);

// Why a run failed (SweepRun::failure), first cause first: an error, a failsafe abort, a
// reference defect, then, without a catch, where the last crossing went (metrics
// weak_point_miss_count, miss_beside_m; absent: "miss_distance"). "none" for a success.
std::string sweep_failure(const SweepRun& run, const std::map<std::string, double>& metrics);

// One per_run entry of sweep.json, and back: sweep_run_from_json(sweep_run_json(x)) == x (a null
// miss_distance_m / catch_edge_distance_m reads back as -1 / 0, a null tension or time as NaN).
// sweep_run_from_json throws nlohmann::json::exception on a missing key or a wrong type.
nlohmann::json sweep_run_json(const SweepRun& x);
SweepRun sweep_run_from_json(const nlohmann::json& j);

// sweep.json, as an object and as text; and back (throws nlohmann::json::exception when a key
// is missing or has the wrong type; a sweep.json without shard/overrides reads as 1 of 1, none).
nlohmann::json sweep_json_object(const SweepResult& r);
std::string sweep_json(const SweepResult& r);
SweepResult sweep_from_json(const nlohmann::json& j);

// Writes dir/sweep.json (creating dir) under a temporary name renamed into place; throws
// std::runtime_error naming the file when it cannot.
void write_sweep_json(const SweepResult& r, const std::string& dir);

// What merge_sweeps() refuses, in one line naming the folders or shards.
class MergeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads every dirs[k]/sweep.json and joins the shards of one sweep: same scenario, overrides,
// shard count, seeds_total and first_seed; each shard 1..K exactly once; no seed twice; each
// shard holding its slice. The result is the unsharded sweep's (runs in seed order, tallied
// again, 1 of 1) with wall_time_s the shards' sum and jobs their maximum. Throws MergeError.
SweepResult merge_sweeps(const std::vector<std::string>& dirs);

}  // namespace slung::io
