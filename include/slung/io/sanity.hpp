// Physical sanity of a run, checked on every logged row (scenario/sanity.hpp has the bounds):
// a multirotor, the load or the net that falls (or goes below a given ground), two multirotors
// that collide, a commanded force or (single lift) a tracking error beyond its bound for
// hold_s. The first violation ends the run with status "failed" and says what, where and when.
#pragma once

#include <string>
#include <vector>

#include "slung/scenario/scenario.hpp"

namespace slung::io {

class SanityMonitor {
 public:
  // columns: the run's log.csv columns (LOGS.md names).
  SanityMonitor(const scenario::Scenario& s, const std::vector<std::string>& columns);
  // One logged row at time t; returns false (and sets error()) at the first violation.
  bool check(const double* row);
  const std::string& error() const { return error_; }
  const std::string& kind() const { return kind_; }  // "fall", "ground", "collision", ...
  double time() const { return t_fail_; }

 private:
  struct Vehicle {
    std::string name;
    int p = -1, cmd = -1;  // first of three columns
    double thrust_max = 0;
    double over_cmd_since = -1;
  };
  struct Body {
    std::string name;
    int z = -1;
  };
  bool fail(const std::string& kind, double t, std::string msg);
  scenario::SanityParams p_;
  std::vector<Vehicle> uavs_;
  std::vector<Body> bodies_;
  int t_col_ = -1, ref_ = -1;
  bool single_lift_ = false, started_ = false;
  double z_start_ = 0, over_track_since_ = -1;
  std::string error_, kind_;
  double t_fail_ = -1;
};

}  // namespace slung::io
