// Path generation of Section 6.3. Remark 6.1 notes that the gamma-derivatives of the vehicle
// paths are large expressions; they are obtained here exactly by forward-mode automatic
// differentiation (Eigen's AutoDiffScalar, nested once for the second derivative).
#include "slung/guidance/formation_path.hpp"

#include <Eigen/Core>
#include <cmath>
#include <unsupported/Eigen/AutoDiff>

namespace slung {

namespace {

using D1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
using D2 = Eigen::AutoDiffScalar<Eigen::Matrix<D1, 1, 1>>;
template <class T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using M3 = Eigen::Matrix<T, 3, 3>;

double value_of(const D2& x) {
  return x.value().value();
}

// p_L, dp_L/ds, d2p_L/ds2 of the load path at arc length s.
template <class T>
void load_path_t(const LoadPathParams& p, const T& s, V3<T>& x, V3<T>& x_s, V3<T>& x_ss) {
  using std::cos;
  using std::sin;
  if (p.kind == LoadPathKind::kLine) {
    const double c = std::cos(p.heading), sn = std::sin(p.heading);
    x << T(p.origin.x()) + c * s, T(p.origin.y()) + sn * s, T(p.origin.z());
    x_s << T(c), T(sn), T(0.0);
    x_ss << T(0.0), T(0.0), T(0.0);
    return;
  }
  const double R = p.radius;
  const T b = p.heading + p.turn * s / R;
  const T cb = cos(b), sb = sin(b);
  x << p.origin.x() + R * cb, p.origin.y() + R * sb, T(p.origin.z());
  x_s << -p.turn * sb, p.turn * cb, T(0.0);
  x_ss << -cb / R, -sb / R, T(0.0);
}

// Principal rotation by a about axis k (0 = x, 1 = y, 2 = z), as in (6.51)-(6.52).
template <class T>
M3<T> principal(int k, const T& a) {
  using std::cos;
  using std::sin;
  M3<T> r = M3<T>::Identity();
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  r(i, i) = cos(a);
  r(j, j) = cos(a);
  r(i, j) = -sin(a);
  r(j, i) = sin(a);
  return r;
}
template <class T>
M3<T> rot_x(const T& a) {
  return principal(0, a);
}
template <class T>
M3<T> rot_y(const T& a) {
  return principal(1, a);
}
template <class T>
M3<T> rot_z(const T& a) {
  return principal(2, a);
}

// Vehicle path (6.56) at gamma; psi_d (6.53) and the tilt angles as by-products.
template <class T>
void vehicle_path_t(const FormationPathParams& p, const Vec3& rho, const T& gamma, V3<T>& x, T& psi,
                    T& phi, T& theta, V3<T>& a) {
  using std::atan2;
  using std::sqrt;
  V3<T> pl, pl_s, pl_ss;
  load_path_t(p.path, gamma, pl, pl_s, pl_ss);
  T v, v_g;
  speed_profile_t(p.speed, gamma, v, v_g, [](const T& g) { return value_of(g); });
  // (6.53) the path's tangent angle.
  psi = atan2(pl_s.y(), pl_s.x());
  // Load acceleration along the path at the profile speed: a = p'' v^2 + p' v v'.
  a = pl_ss * (v * v) + pl_s * (v * v_g);
  if (p.tilt) {
    // (6.54)-(6.55), exact: R_z(psi) R_x(phi) R_y(theta) e3 = (g e3 - a) / |g e3 - a|.
    V3<T> w = -a;
    w.z() = w.z() + p.g;
    const V3<T> u = rot_z(psi).transpose() * w;
    phi = atan2(-u.y(), u.z());
    theta = atan2(u.x(), sqrt(u.y() * u.y() + u.z() * u.z()));
  } else {
    phi = T(0.0);
    theta = T(0.0);
  }
  // (6.52), (6.56)
  const M3<T> R = rot_z(psi) * rot_x(phi) * rot_y(theta);
  x = pl + R * rho.cast<T>();
}

}  // namespace

Vec3 formation_offset(double mu, double l, double length) {
  // (6.51)
  return rot_z(l) * rot_y(mu) * Vec3(length, 0.0, 0.0);
}

LoadPathPoint load_path(const LoadPathParams& p, double s) {
  LoadPathPoint o;
  load_path_t(p, s, o.p, o.p_s, o.p_ss);
  return o;
}

FormationPathPoint formation_path(const FormationPathParams& p, int i, double gamma) {
  const Vec3 rho =
      i < 0 ? Vec3::Zero()
            : formation_offset(p.mu[static_cast<std::size_t>(i)], p.l[static_cast<std::size_t>(i)],
                               p.length[static_cast<std::size_t>(i)]);
  // gamma as a second-order jet: inner and outer derivative seeds 1.
  D2 g(D1(gamma, Eigen::Matrix<double, 1, 1>(1.0)));
  g.derivatives()(0) = D1(1.0, Eigen::Matrix<double, 1, 1>(0.0));
  V3<D2> x, a;
  D2 psi, phi, theta;
  vehicle_path_t(p, rho, g, x, psi, phi, theta, a);
  FormationPathPoint o;
  for (int k = 0; k < 3; ++k) {
    o.p(k) = x(k).value().value();
    o.p_g(k) = x(k).value().derivatives()(0);
    o.p_gg(k) = x(k).derivatives()(0).derivatives()(0);
    o.a_load(k) = a(k).value().value();
  }
  o.psi = psi.value().value();
  o.psi_g = psi.value().derivatives()(0);
  o.phi_l = phi.value().value();
  o.theta_l = theta.value().value();
  o.R_l = rot_z(o.psi) * rot_x(o.phi_l) * rot_y(o.theta_l);
  o.speed = speed_profile(p.speed, gamma);
  return o;
}

}  // namespace slung
