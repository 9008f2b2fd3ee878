// A run folder as one MCAP file (docs/mcap.md): ROS 2 channels (CDR, ros2msg schemas: poses,
// odometry, setpoints, cable wrenches), Foxglove channels (JSON: frame transforms, the 3D
// scene, events) and every log.csv signal (/log/ENTITY), with summary.json and scenario.yaml
// attached. Frames: slung's NED and FRD become ENU and FLU (io/ros_frames.hpp). Log time =
// simulation time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "slung/io/mcap.hpp"
#include "slung/io/metrics.hpp"  // Series

namespace slung::io {

struct McapOptions {
  mcap::Compression compression = mcap::Compression::kZstd;
};

struct McapStats {
  std::uint64_t bytes = 0;     // file size
  std::uint64_t messages = 0;  // message records
  int channels = 0;
  double seconds = 0;  // wall time of the conversion
};

// Bad input to convert: not a run folder, a truncated or malformed log.csv or summary.json.
struct RunFolderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes a run's MCAP file as the run goes: rows are handed over in blocks to a writer thread
// (when threaded), which encodes and compresses them while the simulation goes on; finish()
// adds what only the end knows (events, the static scene, summary.json, scenario.yaml) and
// renames the file into place. The bytes depend only on the rows, the description and the
// summary, never on the threading: `slung run --mcap` and `slung convert` give the same file.
class McapRunWriter {
 public:
  // columns: log.csv's header; description: summary.json's "bodies" and "cables" (the cable
  // colour scale comes from them, see docs/mcap.md). Throws std::runtime_error when out_file
  // cannot be written, std::invalid_argument when the first column is not t.
  McapRunWriter(const std::vector<std::string>& columns, const nlohmann::json& description,
                const std::filesystem::path& out_file, const McapOptions& opt, bool threaded);
  // Not finished: stops the writer and removes the temporary file.
  ~McapRunWriter();
  McapRunWriter(const McapRunWriter&) = delete;
  McapRunWriter& operator=(const McapRunWriter&) = delete;

  // One log row (columns.size() values), copied.
  void add_row(const double* row);
  // Throws std::runtime_error when a write failed (then nothing is left) or the log had no row.
  McapStats finish(const nlohmann::json& summary, const std::string& summary_text,
                   const std::string& scenario_yaml);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The whole log at once (through McapRunWriter, unthreaded).
McapStats write_run_mcap(const Series& log, const nlohmann::json& summary,
                         const std::string& summary_text, const std::string& scenario_yaml,
                         const std::filesystem::path& out_file, const McapOptions& opt = {});

// `slung convert DIR --to mcap`: reads DIR's log.csv, summary.json and scenario.yaml and writes
// out_file (default DIR/run.mcap). Throws RunFolderError for a folder that is not a complete run
// folder (no log.csv or summary.json, a truncated log, a log that ends before the run did).
McapStats convert_run_to_mcap(const std::filesystem::path& dir,
                              const std::filesystem::path& out_file, const McapOptions& opt = {});

}  // namespace slung::io
