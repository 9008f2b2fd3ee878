#include "slung/dynamics/wind.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace slung {

namespace {

// Lateral/vertical Dryden filter H(s) = sigma sqrt(tau) (1 + sqrt3 tau s) / (1 + tau s)^2 driven
// by unit-intensity white noise; its stationary variance is sigma^2 (see docs/models.md).
// State space (controllable form) x1' = x2, x2' = (-x1 - 2 tau x2 + n) / tau^2,
// y = sigma sqrt(tau) (x1 + sqrt3 tau x2).
struct SecondOrder {
  Eigen::Matrix2d Ad;  // exact discrete transition
  Eigen::Matrix2d Lq;  // Cholesky factor of the discrete process noise covariance
};

SecondOrder discretize(double tau, double dt) {
  // Continuous A = [[0, 1], [-1/tau^2, -2/tau]], repeated eigenvalue -1/tau.
  const double a = 1.0 / tau, e = std::exp(-a * dt);
  SecondOrder d;
  d.Ad << e * (1 + a * dt), e * dt, -a * a * e * dt, e * (1 - a * dt);
  // Discrete covariance Q = int_0^dt Phi(s) b b^T Phi(s)^T ds with b = [0, 1/tau^2]; closed form
  // via Phi(s) b = (1/tau^2) [s e^{-as}, (1 - a s) e^{-as}].
  const auto I = [a](int n, double t) {  // int_0^t s^n e^{-2as} ds for n = 0, 1, 2
    const double k = 2 * a, ek = std::exp(-k * t);
    if (n == 0) return (1 - ek) / k;
    if (n == 1) return (1 - ek * (1 + k * t)) / (k * k);
    return (2 - ek * (k * k * t * t + 2 * k * t + 2)) / (k * k * k);
  };
  const double s4 = std::pow(tau, -4.0);
  const double q11 = s4 * I(2, dt);
  const double q12 = s4 * (I(1, dt) - a * I(2, dt));
  const double q22 = s4 * (I(0, dt) - 2 * a * I(1, dt) + a * a * I(2, dt));
  const double l11 = std::sqrt(std::max(q11, 0.0));
  const double l21 = l11 > 0 ? q12 / l11 : 0.0;
  const double l22 = std::sqrt(std::max(q22 - l21 * l21, 0.0));
  d.Lq << l11, 0.0, l21, l22;
  return d;
}

double stationary_output(double sigma, double tau, const Eigen::Vector2d& x) {
  return sigma * std::sqrt(tau) * (x(0) + std::numbers::sqrt3 * tau * x(1));
}

}  // namespace

namespace {

// Adds the 1-cosine gust (0 at its start and end, `amplitude` at its middle) while it blows.
void add_gust(Eigen::Vector3d& v, const GustParams& g, double t) {
  const double tau = t - g.start;
  if (tau > 0.0 && tau < g.duration)
    v += 0.5 * g.amplitude * (1.0 - std::cos(2.0 * std::numbers::pi * tau / g.duration));
}

void draw_random_gusts(const RandomGustParams& p, WindState& s, std::uint64_t seed) {
  if (p.rate <= 0.0) return;
  std::mt19937_64 g(seed ^ 0xA5A5F00DCAFEBEEFULL);
  std::exponential_distribution<double> gap(p.rate);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double t = p.start + gap(g);
  while (t < p.until && s.n_random_gusts < kMaxRandomGusts) {
    GustParams& x = s.random_gusts[static_cast<std::size_t>(s.n_random_gusts++)];
    x.start = t;
    x.duration = p.duration_min + (p.duration_max - p.duration_min) * u01(g);
    for (int i = 0; i < 3; ++i) x.amplitude(i) = p.amplitude(i) * (2.0 * u01(g) - 1.0);
    t += gap(g);
  }
}

}  // namespace

Eigen::Vector3d random_gust_velocity(const WindState& s, double t) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int i = 0; i < s.n_random_gusts; ++i)
    add_gust(v, s.random_gusts[static_cast<std::size_t>(i)], t);
  return v;
}

void wind_init(const WindParams& w, WindState& s, std::uint64_t seed) {
  s = WindState{};
  s.rng.seed(seed);
  draw_random_gusts(w.random_gusts, s, seed);
  if (!w.dryden.enabled) return;
  // Start from the stationary distribution: run the filters for ten time constants.
  const double V = std::max(w.dryden.airspeed, 0.1);
  const double t_settle = 10.0 * w.dryden.length.maxCoeff() / V;
  const double dt = t_settle / 2000.0;
  for (int i = 0; i < 2000; ++i) wind_advance(w, s, dt);
}

void wind_advance(const WindParams& w, WindState& s, double dt) {
  if (!w.dryden.enabled) return;
  const double V = std::max(w.dryden.airspeed, 0.1);
  std::normal_distribution<double> n01(0.0, 1.0);
  // u: first-order Gauss-Markov with time constant L_u / V, exact discretisation.
  const double tu = w.dryden.length.x() / V, eu = std::exp(-dt / tu);
  s.xu = eu * s.xu + std::sqrt(1.0 - eu * eu) * n01(s.rng);
  // v, w: second-order Dryden filters.
  const double tv = w.dryden.length.y() / V, tw = w.dryden.length.z() / V;
  const SecondOrder dv = discretize(tv, dt), dw = discretize(tw, dt);
  const Eigen::Vector2d nv(n01(s.rng), n01(s.rng)), nw(n01(s.rng), n01(s.rng));
  s.xv = dv.Ad * s.xv + dv.Lq * nv;
  s.xw = dw.Ad * s.xw + dw.Lq * nw;
  s.turbulence << w.dryden.sigma.x() * s.xu, stationary_output(w.dryden.sigma.y(), tv, s.xv),
      stationary_output(w.dryden.sigma.z(), tw, s.xw);
}

Eigen::Vector3d gust_velocity(const WindParams& w, double t) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (const GustParams& g : w.gusts) add_gust(v, g, t);
  return v;
}

}  // namespace slung
