// Swing damping of a suspended load, thesis Section 3.7: ZV input shaper (3.76)-(3.79),
// delayed feedback (3.80)-(3.82) and the sigmoid gain schedule (3.83)-(3.85).
// All run at a fixed sample period dt (s); buffers are sized once at init, never in update.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace slung {

// Fixed-period history of W-vectors with fractional-delay (linear) interpolation.
template <int W>
class DelayLine {
 public:
  using Row = Eigen::Matrix<double, W, 1>;
  // Capacity for delays up to max_delay (s) at period dt (s); filled with `initial`.
  void init(double dt, double max_delay, const Row& initial) {
    dt_ = dt;
    buf_.assign(static_cast<std::size_t>(std::ceil(max_delay / dt)) + 3, initial);
    head_ = 0;
  }
  void push(const Row& x) {
    head_ = (head_ + 1) % buf_.size();
    buf_[head_] = x;
  }
  // The value pushed `delay` seconds ago (delay >= 0), linearly interpolated.
  Row at(double delay) const {
    const double s = delay / dt_;
    const auto n = static_cast<std::size_t>(std::floor(s));
    const double frac = s - static_cast<double>(n);
    return (1.0 - frac) * sample(n) + frac * sample(n + 1);
  }
  // The sample pushed n periods ago (n = 0 is the newest).
  const Row& sample(std::size_t n) const {
    const std::size_t m = buf_.size();
    return buf_[(head_ + m - (n % m)) % m];
  }
  double dt() const { return dt_; }

 private:
  std::vector<Row> buf_;
  std::size_t head_ = 0;
  double dt_ = 1.0;
};

using Xi = Eigen::Matrix<double, 9, 1>;  // [r, r', r''] stacked, (3.79)/(3.82)

// (3.76)-(3.78) zero-vibration shaper for the pendulum mode.
struct ZvShaperParams {
  double omega_n = 1.53;  // natural frequency sqrt(g / L) (rad/s)
  double zeta = 0.0;      // damping ratio of the mode
};

struct ZvShaperCoefficients {
  double t2, A1, A2;
};

inline ZvShaperCoefficients zv_coefficients(const ZvShaperParams& p) {
  const double wd = p.omega_n * std::sqrt(1.0 - p.zeta * p.zeta);
  const double K = std::exp(-p.zeta * std::numbers::pi / std::sqrt(1.0 - p.zeta * p.zeta));
  return {std::numbers::pi / wd, 1.0 / (1.0 + K), K / (1.0 + K)};
}

class ZvShaper {
 public:
  void init(const ZvShaperParams& p, double dt, const Xi& initial) {
    c_ = zv_coefficients(p);
    line_.init(dt, c_.t2, initial);
  }
  // (3.79) xi_I = A1 xi(t) + A2 xi(t - t2).
  Xi update(const Xi& xi) {
    line_.push(xi);
    return c_.A1 * xi + c_.A2 * line_.at(c_.t2);
  }
  const ZvShaperCoefficients& coefficients() const { return c_; }

 private:
  ZvShaperCoefficients c_{};
  DelayLine<9> line_;
};

// (3.80)-(3.82) delayed feedback of the load angles (inertial phi_L, theta_L and rates).
struct DelayedFeedbackParams {
  double gain = 0.325;          // G_d
  double delay_factor = 0.325;  // tau_d = delay_factor * 2 pi / omega_d
  double omega_d = 1.53;        // damped pendulum frequency (rad/s)
  double length = 4.2;          // wire length L used by the feedback (m)
};

class DelayedFeedback {
 public:
  void init(const DelayedFeedbackParams& p, double dt) {
    p_ = p;
    tau_ = p.delay_factor * 2.0 * std::numbers::pi / p.omega_d;
    line_.init(dt, tau_ + 2.0 * dt, Eigen::Vector4d::Zero());
  }
  // Pushes the measured [phi_L, theta_L, phi_L', theta_L'] and returns xi_D of (3.82).
  Xi update(const Eigen::Vector4d& angles) {
    line_.push(angles);
    const double dt = line_.dt();
    const Eigen::Vector4d m = line_.at(tau_);
    // Angular accelerations at t - tau_d by a central difference of the delayed rates.
    const Eigen::Vector4d before = line_.at(tau_ + dt), after = line_.at(tau_ - dt);
    const double ddph = (after(2) - before(2)) / (2.0 * dt);
    const double ddth = (after(3) - before(3)) / (2.0 * dt);
    const double GL = p_.gain * p_.length;
    const double sf = std::sin(m(0)), cf = std::cos(m(0)), st = std::sin(m(1)), ct = std::cos(m(1));
    Xi xi = Xi::Zero();
    // x_r = G L sin th(t - tau), y_r = -G L sin ph(t - tau), and their first two derivatives.
    xi(0) = GL * st;
    xi(1) = -GL * sf;
    xi(3) = GL * ct * m(3);
    xi(4) = -GL * cf * m(2);
    xi(6) = GL * (ct * ddth - st * m(3) * m(3));
    xi(7) = -GL * (cf * ddph - sf * m(2) * m(2));
    return xi;
  }
  double delay() const { return tau_; }

 private:
  DelayedFeedbackParams p_;
  double tau_ = 0.0;
  DelayLine<4> line_;
};

// (3.83)-(3.85): p_k = fraction of the last N reference accelerations below a_t, S = logistic.
struct SigmoidParams {
  double k = 30.0;
  double p_c = 0.7;
  double a_threshold = 0.2;  // a_t (m/s^2)
  double window = 2.0;       // N dt (s)
};

class SigmoidSchedule {
 public:
  void init(const SigmoidParams& p, double dt) {
    p_ = p;
    n_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(p.window / dt)));
    below_.assign(n_, 1);  // starting at rest: all samples below the threshold
    count_ = n_;
    head_ = 0;
  }
  // Pushes |r''| of the shaped reference and returns S(p_k). The window holds the N newest
  // samples a_k ... a_{k-N+1} (the thesis' (3.84) sums N+1 terms but divides by N).
  double update(double a_norm) {
    head_ = (head_ + 1) % n_;
    count_ -= below_[head_];
    below_[head_] = a_norm < p_.a_threshold ? 1 : 0;
    count_ += below_[head_];
    p_k_ = static_cast<double>(count_) / static_cast<double>(n_);
    return 1.0 / (1.0 + std::exp(-p_.k * (p_k_ - p_.p_c)));
  }
  double fraction() const { return p_k_; }

 private:
  SigmoidParams p_;
  std::vector<unsigned char> below_;
  std::size_t n_ = 1, head_ = 0, count_ = 0;
  double p_k_ = 1.0;
};

}  // namespace slung
