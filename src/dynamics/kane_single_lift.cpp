#include "slung/dynamics/kane_single_lift.hpp"

#include <cmath>

namespace slung {

void kane_terms(const KaneParams& k, double ph, double th, double dph, double dth, KaneTerms& out) {
  const double cf = std::cos(ph), sf = std::sin(ph), ct = std::cos(th), st = std::sin(th);
  const double L = k.L, mL = k.m_L, mt = k.m_c + k.m_L;
  out.r_L << L * st, -L * sf * ct, L * cf * ct;
  // J = d p_L / d(ph, th).
  out.J << 0.0, L * ct,  //
      -L * cf * ct, L * sf * st, -L * sf * ct, -L * cf * st;
  // Jdot = sum_i dJ/dq_i q_i'.
  out.Jdot << 0.0, -L * st * dth,  //
      L * (sf * ct * dph + cf * st * dth), L * (cf * st * dph + sf * ct * dth),
      -L * (cf * ct * dph - sf * st * dth), -L * (cf * ct * dth - sf * st * dph);
  // (3.31) with (3.35): M = [[mt I, mL J], [mL J^T, mL J^T J + eps diag(sin^2 th, 0)]].
  out.M.setZero();
  out.M.topLeftCorner<3, 3>().diagonal().setConstant(mt);
  out.M.topRightCorner<3, 2>() = mL * out.J;
  out.M.bottomLeftCorner<2, 3>() = mL * out.J.transpose();
  const double a = mL * L * L * ct * ct + k.epsilon * st * st;
  out.M(3, 3) = a;
  out.M(4, 4) = mL * L * L;
  // (3.32) with (3.36), from the Christoffel symbols: C[1:3,4:5] = mL Jdot; angle block with
  // a' = dM44/dth = (eps - mL L^2) sin 2th: C44 = a' th'/2, C45 = a' ph'/2, C54 = -a' ph'/2.
  out.C.setZero();
  out.C.topRightCorner<3, 2>() = mL * out.Jdot;
  const double da = (k.epsilon - mL * L * L) * std::sin(2.0 * th);
  out.C(3, 3) = 0.5 * da * dth;
  out.C(3, 4) = 0.5 * da * dph;
  out.C(4, 3) = -0.5 * da * dph;
  // (3.30).
  out.G << 0.0, 0.0, -k.g * mt, L * k.g * mL * ct * sf, L * k.g * mL * cf * st;
}

Vec5 kane_accel(const KaneParams& k, const KaneTerms& t, const Vec5& nu, const Vec5& tau_gen) {
  // Right-hand side of (3.29).
  Vec5 rhs = tau_gen - t.C * nu - t.G;
  rhs(3) -= k.d * nu(3);
  rhs(4) -= k.d * nu(4);
  // Block elimination: M = [[mt I, B], [B^T, A]], S = A - B^T B / mt (diagonal, since J^T J is).
  const double mt = k.m_c + k.m_L;
  const Eigen::Matrix<double, 3, 2> B = t.M.topRightCorner<3, 2>();
  const Eigen::Matrix2d S = t.M.bottomRightCorner<2, 2>() - (B.transpose() * B) / mt;
  const Eigen::Vector2d rq = rhs.tail<2>() - B.transpose() * rhs.head<3>() / mt;
  Vec5 acc;
  acc.tail<2>() << rq(0) / S(0, 0), rq(1) / S(1, 1);
  acc.head<3>() = (rhs.head<3>() - B * acc.tail<2>()) / mt;
  return acc;
}

Eigen::Vector3d pivot_damping_force(const KaneParams& k, const KaneTerms& t, double dph,
                                    double dth) {
  // f = -J (J^T J)^-1 d q', with J^T J = L^2 diag(cos^2 th, 1).
  const Eigen::Vector2d jtj(t.J.col(0).squaredNorm(), t.J.col(1).squaredNorm());
  const Eigen::Vector2d w(jtj(0) > 1e-12 ? -k.d * dph / jtj(0) : 0.0, -k.d * dth / jtj(1));
  return t.J * w;
}

double kane_energy(const KaneParams& k, const Eigen::Vector3d& p, const Vec5& nu, double ph,
                   double th, const Eigen::Vector3d& F_const) {
  KaneTerms t;
  kane_terms(k, ph, th, 0.0, 0.0, t);
  const double kinetic = 0.5 * nu.dot(t.M * nu);
  // NED: potential of gravity is -m g z.
  const double potential = -k.g * (k.m_c * p.z() + k.m_L * (p.z() + t.r_L.z()));
  return kinetic + potential - F_const.dot(p);
}

}  // namespace slung
