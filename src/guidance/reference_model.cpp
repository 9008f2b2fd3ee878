#include "slung/guidance/reference_model.hpp"

#include "slung/sim/integrators.hpp"

namespace slung {

Eigen::Vector4d reference_gains(const ReferenceModelParams& p) {
  // Matching the cascade to (3.70): k4 k3 k2 k1 = w^4, k4 k3 k2 = 4 z w^3, k4 k3 = (2+4z^2) w^2,
  // k4 = 4 z w.
  const double w = p.omega, z = p.zeta;
  const double k4 = 4.0 * z * w;
  const double k3 = (2.0 + 4.0 * z * z) * w * w / k4;
  const double k2 = 4.0 * z * w * w * w / (k4 * k3);
  const double k1 = w * w * w * w / (k4 * k3 * k2);
  return {k1, k2, k3, k4};
}

void reference_advance(const ReferenceModelParams& p, ReferenceState& s, const Eigen::Vector3d& x_d,
                       double dt) {
  const Eigen::Vector4d k = reference_gains(p);
  using X = Eigen::Matrix<double, 12, 1>;
  X x;
  x << s.x, s.v, s.a, s.j;
  const auto f = [&](double, const X& y, X& dy) {
    // (3.72)-(3.75).
    const Eigen::Vector3d tau1 = sat_norm(k(0) * (x_d - y.segment<3>(0)), p.v_max);
    const Eigen::Vector3d tau2 = sat_norm(k(1) * (tau1 - y.segment<3>(3)), p.a_max);
    const Eigen::Vector3d tau3 = sat_norm(k(2) * (tau2 - y.segment<3>(6)), p.j_max);
    dy.segment<3>(0) = y.segment<3>(3);
    dy.segment<3>(3) = y.segment<3>(6);
    dy.segment<3>(6) = y.segment<3>(9);
    // (3.71) x'''' = u.
    dy.segment<3>(9) = k(3) * (tau3 - y.segment<3>(9));
  };
  rk4_step(f, 0.0, x, dt);
  // Saturating integrators: the cascade's inner loops are underdamped and would overshoot a
  // saturated command by a fraction of a percent; the states are kept inside their limits.
  s.x = x.segment<3>(0);
  s.v = sat_norm(x.segment<3>(3), p.v_max);
  s.a = sat_norm(x.segment<3>(6), p.a_max);
  s.j = sat_norm(x.segment<3>(9), p.j_max);
}

}  // namespace slung
