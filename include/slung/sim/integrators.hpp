// Explicit integrators for x' = f(t, x) on fixed-size Eigen vectors.
// f is called as f(t, x, dxdt) and must not allocate.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace slung {

enum class IntegratorKind { kRk4, kRk45 };

// Stage buffers, sized once (dynamic-size X) so that a step does not allocate.
template <class X>
struct RkBuffers {
  X k1, k2, k3, k4, k5, k6, k7, y, err;
  void resize(Eigen::Index n) {
    for (X* v : {&k1, &k2, &k3, &k4, &k5, &k6, &k7, &y, &err}) v->setZero(n);
  }
};

// Classical fourth-order Runge-Kutta, one step of size h, with caller-owned buffers.
template <class X, class F>
void rk4_step(F&& f, double t, X& x, double h, RkBuffers<X>& buf) {
  X &k1 = buf.k1, &k2 = buf.k2, &k3 = buf.k3, &k4 = buf.k4, &tmp = buf.y;
  f(t, x, k1);
  tmp = x + 0.5 * h * k1;
  f(t + 0.5 * h, tmp, k2);
  tmp = x + 0.5 * h * k2;
  f(t + 0.5 * h, tmp, k3);
  tmp = x + h * k3;
  f(t + h, tmp, k4);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Classical fourth-order Runge-Kutta for fixed-size X.
template <class X, class F>
void rk4_step(F&& f, double t, X& x, double h) {
  RkBuffers<X> buf;
  rk4_step(f, t, x, h, buf);
}

// Error control of the adaptive Dormand-Prince integrator.
struct Rk45Options {
  double rtol = 1e-9;
  double atol = 1e-12;
  double h_min = 1e-9;  // s; below this the step is accepted anyway and counted as forced
};

struct Rk45Stats {
  long accepted = 0;
  long rejected = 0;
  long forced = 0;
};

// Adaptive Dormand-Prince RK5(4) from t to t + span with embedded error control.
// h is the suggested first step, updated in place for the next call. Fixed-size X: no allocation.
template <class X, class F>
void rk45_advance(F&& f, double t, X& x, double span, double& h, const Rk45Options& opt,
                  Rk45Stats& stats, RkBuffers<X>& buf) {
  // Dormand-Prince tableau.
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  // Error coefficients: b (5th order) minus b* (4th order).
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  const double t_end = t + span;
  X &k1 = buf.k1, &k2 = buf.k2, &k3 = buf.k3, &k4 = buf.k4, &k5 = buf.k5, &k6 = buf.k6,
    &k7 = buf.k7, &y = buf.y, &err = buf.err;
  h = std::clamp(h, opt.h_min, span);
  f(t, x, k1);
  while (t < t_end) {
    const double remaining = t_end - t;
    const bool last = h >= remaining * (1.0 - 1e-12);
    const double h_keep = h;
    if (last) h = remaining;
    f(t + c2 * h, y = x + h * (a21 * k1), k2);
    f(t + c3 * h, y = x + h * (a31 * k1 + a32 * k2), k3);
    f(t + c4 * h, y = x + h * (a41 * k1 + a42 * k2 + a43 * k3), k4);
    f(t + c5 * h, y = x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4), k5);
    f(t + h, y = x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5), k6);
    y = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    f(t + h, y, k7);
    err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    // Scaled RMS error norm.
    double sum = 0.0;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
      const double sc = opt.atol + opt.rtol * std::max(std::abs(x(i)), std::abs(y(i)));
      sum += (err(i) / sc) * (err(i) / sc);
    }
    const double enorm = std::sqrt(sum / static_cast<double>(x.size()));
    const bool forced = h <= opt.h_min;
    if (enorm <= 1.0 || forced) {
      if (enorm > 1.0) ++stats.forced;
      ++stats.accepted;
      t = last ? t_end : t + h;
      x = y;
      k1 = k7;  // first-same-as-last
    } else {
      ++stats.rejected;
    }
    // Step-size update with safety factor 0.9 and growth limited to [0.2, 5].
    const double fac = enorm > 0.0 ? 0.9 * std::pow(enorm, -0.2) : 5.0;
    // A step shortened to hit t_end does not shrink the suggestion for the next call.
    const double h_new = h * std::clamp(fac, 0.2, 5.0);
    h = std::max(last && enorm <= 1.0 ? std::max(h_new, h_keep) : h_new, opt.h_min);
  }
}

// Adaptive Dormand-Prince for fixed-size X.
template <class X, class F>
void rk45_advance(F&& f, double t, X& x, double span, double& h, const Rk45Options& opt,
                  Rk45Stats& stats) {
  RkBuffers<X> buf;
  rk45_advance(f, t, x, span, h, opt, stats, buf);
}

}  // namespace slung
