// Fills one log row (or a block of it) left to right, without allocating: the plants' truth
// columns, the controllers' signals and the monitors' columns.
#pragma once

#include "slung/math/rotation.hpp"

namespace slung {

class RowWriter {
 public:
  explicit RowWriter(double* row) : row_(row) {}
  void put(double v) { row_[n_++] = v; }
  void put(const Vec3& v) {
    row_[n_++] = v.x();
    row_[n_++] = v.y();
    row_[n_++] = v.z();
  }
  int count() const { return n_; }

 private:
  double* row_;
  int n_ = 0;
};

}  // namespace slung
