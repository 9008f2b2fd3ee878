#include "slung/control/path_following.hpp"

#include <cmath>

namespace slung {

namespace {

double wrap(double a) {
  return std::remainder(a, 2.0 * 3.14159265358979323846);
}

}  // namespace

PathFollowingLaw path_following_law(const PathFollowingParams& p, int i, double gamma,
                                    double gamma_dot, const PathFollowingInput& in) {
  PathFollowingLaw o;
  o.path = formation_path(p.path, i, gamma);
  const FormationPathPoint& P = o.path;
  const double vL = P.speed.v, vL_g = P.speed.v_g;
  const double m = in.mass;
  // (6.19), (6.20), (6.23)
  o.z1 = in.p - P.p;
  o.z_psi = wrap(in.psi - P.psi);
  o.eta = gamma_dot - vL;
  // (6.30) virtual control, (6.26)
  const Vec3 alpha = -p.Kp.cwiseProduct(o.z1) + P.p_g * vL;
  o.z2 = in.v - alpha;
  // (6.36)-(6.38) alpha' = sigma + h2 eta: sigma is known now, h2 multiplies eta.
  const Vec3 sigma = -p.Kp.cwiseProduct(in.v - P.p_g * vL) + (P.p_gg * vL + P.p_g * vL_g) * vL;
  const Vec3 h2 = p.Kp.cwiseProduct(P.p_g) + P.p_gg * vL + P.p_g * vL_g;
  // (6.33), (6.41)
  const double h1 = -o.z1.dot(P.p_g) - o.z_psi * P.psi_g;
  o.h3 = h1 - m * o.z2.dot(h2);
  // (6.39): tau = -tau_L - z1 + D alpha + (weight) + M sigma - K_d z2, in {n} with gravity +z.
  o.F = -in.f_load - o.z1 + p.D.cwiseProduct(alpha) - m * p.g * Vec3::UnitZ() + m * sigma -
        p.Kd.cwiseProduct(o.z2);
  // (6.31)
  o.r = -p.k_psi * o.z_psi + P.psi_g * vL;
  // (6.50) for vehicle i from what its neighbours sent.
  double sum_g = 0.0, sum_gd = 0.0;
  for (int k = 0; k < in.n_nb; ++k) {
    sum_g += gamma - in.nb_gamma[k];
    sum_gd += gamma_dot - in.nb_gamma_dot[k];
  }
  if (p.coordinate) o.v_tilde = -p.K1 * sum_gd - p.K2 * (gamma_dot - vL + p.K1 * sum_g);
  // (6.44) with -h3: (6.43) needs gamma'' = -k_eta eta - h3 + v_L' gamma' + v~ for (6.45).
  o.gamma_ddot = -p.k_eta * o.eta - o.h3 + vL_g * gamma_dot + o.v_tilde;
  const double deg = static_cast<double>(in.n_nb);
  o.c_self = p.k_eta + (p.coordinate ? p.K2 + p.K1 * deg : 0.0);
  o.k_self = p.coordinate ? p.K2 * p.K1 * deg : 0.0;
  o.k_nb = p.coordinate ? p.K2 * p.K1 : 0.0;
  o.nb_rate_sum = 0.0;
  for (int k = 0; k < in.n_nb; ++k) o.nb_rate_sum += in.nb_gamma_dot[k];
  // (6.42)
  o.V3 = 0.5 * o.z1.squaredNorm() + 0.5 * o.z_psi * o.z_psi + 0.5 * m * o.z2.squaredNorm() +
         0.5 * o.eta * o.eta;
  return o;
}

Vec3 path_following_update(const PathFollowingParams& p, int i, PathFollowingState& s,
                           const PathFollowingInput& in, double dt) {
  if (!s.started) {
    s.started = true;
    s.psi_cmd = in.psi;
  }
  const PathFollowingLaw law = path_following_law(p, i, s.gamma, s.gamma_dot, in);
  // Backward Euler in the stiff linear terms: the damping c gamma' and the coupling
  // K2 K1 sum_j (gamma - gamma_j), whose change over dt is dt (deg gamma' - sum_j gamma_j'),
  // the neighbours' rates as received; the rest of gamma'' explicit.
  const double gd = (s.gamma_dot * (1.0 + dt * law.c_self) + dt * law.gamma_ddot +
                     dt * dt * law.k_nb * law.nb_rate_sum) /
                    (1.0 + dt * law.c_self + dt * dt * law.k_self);
  s.gamma += dt * gd;
  s.gamma_dot = gd;
  s.psi_cmd = wrap(s.psi_cmd + dt * law.r);
  s.p_d = law.path.p;
  s.z1 = law.z1;
  s.z2 = law.z2;
  s.z_psi = law.z_psi;
  s.eta = law.eta;
  s.v_L = law.path.speed.v;
  s.v_tilde = law.v_tilde;
  s.h3 = law.h3;
  s.gamma_ddot = law.gamma_ddot;
  return law.F;
}

}  // namespace slung
