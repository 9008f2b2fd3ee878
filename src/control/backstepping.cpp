#include "slung/control/backstepping.hpp"

#include <Eigen/Cholesky>

namespace slung {

Eigen::Vector3d backstepping_update(const BacksteppingParams& p, BacksteppingState& s,
                                    const BacksteppingInput& in, double dt) {
  KaneTerms t;
  kane_terms(p.model, in.phi_L, in.theta_L, in.dphi_L, in.dtheta_L, t);
  const Eigen::Matrix3d K1 = p.K1.asDiagonal();
  // (3.37), (3.44), (3.38): z1 = p - r, alpha_1:3 = r' - K1 z1, z2 = nu - alpha.
  const Eigen::Vector3d z1 = in.p - in.r;
  Vec5 alpha;
  alpha.head<3>() = in.r_dot - K1 * z1;
  alpha.tail<2>() = s.alpha45;
  Vec5 nu;
  nu << in.v, in.dphi_L, in.dtheta_L;
  const Vec5 z2 = nu - alpha;
  // (3.56) alpha_1:3' = r'' - K1 H z2 + K1 K1 z1.
  const Eigen::Vector3d alpha13_dot = in.r_ddot - K1 * z2.head<3>() + K1 * K1 * z1;
  // gamma below (3.55).
  const Eigen::Vector2d gamma = -t.G.tail<2>() + p.K2.tail<2>().cwiseProduct(z2.tail<2>()) -
                                t.M.bottomLeftCorner<2, 3>() * alpha13_dot;
  // (3.59) M_a alpha_4:5' = -D_a alpha_4:5 - C_a alpha_4:5 + gamma.
  const Eigen::Matrix2d Ma = t.M.bottomRightCorner<2, 2>();
  const Eigen::Matrix2d Ca = t.C.bottomRightCorner<2, 2>();
  const Eigen::Vector2d rhs = -p.model.d * s.alpha45 - Ca * s.alpha45 + gamma;
  const Eigen::Vector2d alpha45_dot = Ma.ldlt().solve(rhs);
  // (3.57).
  const Eigen::Vector3d F = t.C.topRightCorner<3, 2>() * s.alpha45 + t.G.head<3>() - z1 +
                            t.M.topLeftCorner<3, 3>() * alpha13_dot +
                            t.M.topRightCorner<3, 2>() * alpha45_dot -
                            p.K2.head<3>().cwiseProduct(z2.head<3>()) - s.w_hat;
  // Diagnostics, then the controller states forward over dt: (3.59) and (3.49).
  s.z1 = z1;
  s.z2 = z2;
  s.alpha45_dot = alpha45_dot;
  s.alpha45 += dt * alpha45_dot;
  s.w_hat += dt * p.rho * z2.head<3>();
  return F;
}

}  // namespace slung
