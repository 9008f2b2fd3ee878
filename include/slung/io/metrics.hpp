// Scenario metrics computed from the logged time series (single-lift family).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "slung/io/column_store.hpp"
#include "slung/world/multibody_sim.hpp"
#include "slung/world/recovery_sim.hpp"

namespace slung::io {

// Columns of a run by name: held in memory, or read on first use from a ColumnStore on disk
// (a long run's log: only the columns a metric asks for are ever in memory).
struct Series {
  std::vector<std::string> names;
  mutable std::vector<std::vector<double>> cols;  // with a store: filled on first use
  std::shared_ptr<const ColumnStore> store;
  const std::vector<double>& operator[](const std::string& name) const;
  bool has(const std::string& name) const;
  // With a store: frees every column read so far but "t" (references to them dangle); in
  // memory: nothing.
  void unload() const;
  std::size_t rows() const { return store ? store->rows() : cols.empty() ? 0 : cols[0].size(); }

 private:
  mutable std::vector<bool> loaded_;
};

// Metric name (with unit suffix) -> value.
using Metrics = std::map<std::string, double>;

// Limits of the reference model, to report how close the reference came to them.
struct ReferenceLimits {
  double v_max = 1, a_max = 1, j_max = 1;
};

Metrics single_lift_metrics(const Series& s, const ReferenceLimits& lim);

// Multibody family: cable length error of taut rigid cables, tensions, and how well each
// multirotor's body z axis lines up with its cable at the end (Section 4.4.3, Figure 4.4).
Metrics multibody_metrics(const Series& s, const MultibodySimModel& m);

// Recovery family (Chapter 8): catch, miss, fence, tensions at impact, failsafes and abort.
Metrics recovery_metrics(const Series& s, const RecoverySim& sim);

}  // namespace slung::io
