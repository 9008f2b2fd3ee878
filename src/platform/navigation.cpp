// Delayed-measurement IMU/GNSS Kalman filter (thesis Chapter 9); see navigation.hpp.
#include "slung/platform/navigation.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

namespace slung {

namespace {

constexpr double kTimeEps = 1e-9;

// Measurement update with Joseph form, keeping P symmetric positive definite.
template <int M>
void kalman_update(Vec9& x, Mat9& P, const Eigen::Matrix<double, M, 9>& H,
                   const Eigen::Matrix<double, M, 1>& z, const Eigen::Matrix<double, M, 1>& r2) {
  using MatM = Eigen::Matrix<double, M, M>;
  const Eigen::Matrix<double, M, 1> innov = z - H * x;
  MatM S = H * P * H.transpose();
  S.diagonal() += r2;
  const Eigen::LLT<MatM> llt(S);
  // K = P H^T S^-1, computed as (S^-1 H P)^T (S symmetric).
  const Eigen::Matrix<double, 9, M> K = llt.solve(H * P).transpose();
  x += K * innov;
  const Mat9 IKH = Mat9::Identity() - K * H;
  Mat9 Pn = IKH * P * IKH.transpose();
  Pn.noalias() += K * r2.asDiagonal() * K.transpose();
  P = 0.5 * (Pn + Pn.transpose());
}

}  // namespace

std::string validate(const NavParams& p) {
  if (!(p.history > 0.0)) return "navigation: history must be > 0";
  if (!(p.imu_period > 0.0)) return "navigation: imu_period must be > 0";
  if (p.accel_sigma < 0 || p.accel_extra < 0 || p.accel_bias_rw < 0 || p.p0_sigma < 0 ||
      p.v0_sigma < 0 || p.b0_sigma < 0)
    return "navigation: process and initial sigmas must be >= 0";
  if (!(p.sigma_p_fix > 0 && p.sigma_p_float > 0 && (p.sigma_p_code.array() > 0).all() &&
        p.sigma_v_rtk > 0 && p.sigma_v_code > 0))
    return "navigation: measurement sigmas must be > 0";
  return {};
}

void Navigation::init(const NavParams& p, const Vec3& p0, const Vec3& v0) {
  const std::string err = validate(p);
  if (!err.empty()) throw std::invalid_argument(err);
  p_ = p;
  hist_.init(static_cast<std::size_t>(std::ceil(p.history / p.imu_period)) + 2);
  x0_.setZero();
  x0_.segment<3>(0) = p0;
  x0_.segment<3>(3) = v0;
  P0_.setZero();
  P0_.diagonal().segment<3>(0).setConstant(p.p0_sigma * p.p0_sigma);
  P0_.diagonal().segment<3>(3).setConstant(p.v0_sigma * p.v0_sigma);
  if (p.estimate_bias) P0_.diagonal().segment<3>(6).setConstant(p.b0_sigma * p.b0_sigma);
  last_gnss_ = GnssSample{};
  have_gnss_ = false;
  updates_ = stale_ = 0;
}

void Navigation::propagate(const Entry& a, Entry& b) const {
  // Strapdown in {n}: p' = v, v' = R (f - b_a) + g e3, b_a' = w_b. With the acceleration
  // linear over the step (trapezoid between the two IMU samples):
  //   v1 = v0 + T (a0 + a1) / 2,   p1 = p0 + T v0 + T^2 (a0 / 3 + a1 / 6).
  const double T = b.t - a.t;
  const Vec3 ba = a.x.segment<3>(6);
  const Vec3 g = p_.g * Vec3::UnitZ();
  const Vec3 a0 = a.R * (a.f - ba) + g;
  const Vec3 a1 = b.R * (b.f - ba) + g;
  b.x = a.x;
  b.x.segment<3>(0) += T * a.x.segment<3>(3) + T * T * (a0 / 3.0 + a1 / 6.0);
  b.x.segment<3>(3) += 0.5 * T * (a0 + a1);

  Mat9 F = Mat9::Identity();
  F.block<3, 3>(0, 3).diagonal().setConstant(T);
  if (p_.estimate_bias) {
    F.block<3, 3>(0, 6) = -T * T * (a.R / 3.0 + b.R / 6.0);
    F.block<3, 3>(3, 6) = -0.5 * T * (a.R + b.R);
  }
  // Discrete white acceleration noise held over the step: G = [T^2/2 I; T I], Q = G s^2 G^T;
  // bias random walk Q_b = rw^2 T.
  const double s2 = p_.accel_sigma * p_.accel_sigma + p_.accel_extra * p_.accel_extra;
  Mat9 Q = Mat9::Zero();
  Q.block<3, 3>(0, 0).diagonal().setConstant(s2 * T * T * T * T / 4.0);
  Q.block<3, 3>(0, 3).diagonal().setConstant(s2 * T * T * T / 2.0);
  Q.block<3, 3>(3, 0).diagonal().setConstant(s2 * T * T * T / 2.0);
  Q.block<3, 3>(3, 3).diagonal().setConstant(s2 * T * T);
  if (p_.estimate_bias)
    Q.block<3, 3>(6, 6).diagonal().setConstant(p_.accel_bias_rw * p_.accel_bias_rw * T);
  Mat9 P = F * a.P * F.transpose() + Q;
  b.P = 0.5 * (P + P.transpose());
}

void Navigation::correct(Entry& e, const GnssSample& s) const {
  // Noise from the fix type: RTK fix (cm), float (dm), lost -> code GPS (m, bias + white).
  Vec3 sp;
  double sv = p_.sigma_v_rtk;
  switch (s.fix) {
    case GnssFix::kFix:
      sp.setConstant(p_.sigma_p_fix);
      break;
    case GnssFix::kFloat:
      sp.setConstant(p_.sigma_p_float);
      break;
    case GnssFix::kLost:
      sp = p_.sigma_p_code;
      sv = p_.sigma_v_code;
      break;
  }
  if (p_.use_velocity) {
    Eigen::Matrix<double, 6, 9> H = Eigen::Matrix<double, 6, 9>::Zero();
    H.block<6, 6>(0, 0).setIdentity();
    Eigen::Matrix<double, 6, 1> z, r2;
    z << s.p, s.v;
    r2 << sp.cwiseProduct(sp), Vec3::Constant(sv * sv);
    kalman_update<6>(e.x, e.P, H, z, r2);
  } else {
    Eigen::Matrix<double, 3, 9> H = Eigen::Matrix<double, 3, 9>::Zero();
    H.block<3, 3>(0, 0).setIdentity();
    const Vec3 r2 = sp.cwiseProduct(sp);
    kalman_update<3>(e.x, e.P, H, s.p, r2);
  }
  if (!p_.estimate_bias) e.x.segment<3>(6).setZero();
}

void Navigation::imu(double t, const Vec3& f_b, const Mat3& R) {
  if (p_.mode != NavMode::kFused) return;
  Entry e;
  e.t = t;
  e.f = f_b;
  e.R = R;
  if (hist_.empty()) {
    e.x = x0_;
    e.P = P0_;
  } else {
    if (t <= hist_.back().t + kTimeEps) return;  // not newer: ignored
    propagate(hist_.back(), e);
  }
  hist_.push_overwrite(e);
}

void Navigation::gnss(const GnssSample& s) {
  last_gnss_ = s;
  have_gnss_ = true;
  if (p_.mode != NavMode::kFused || hist_.empty()) return;
  // Newest stored state at or before t_meas (a sample newer than the filter applies at once).
  std::size_t n = hist_.size(), j = n;
  for (std::size_t i = n; i-- > 0;)
    if (hist_[i].t <= s.t_meas + kTimeEps) {
      j = i;
      break;
    }
  if (j == n) {
    ++stale_;
    return;
  }
  correct(hist_[j], s);
  ++updates_;
  // Replay the stored IMU inputs from t_meas to now.
  for (std::size_t i = j + 1; i < n; ++i) propagate(hist_[i - 1], hist_[i]);
}

NavEstimate Navigation::estimate(double t) const {
  NavEstimate out;
  out.fix = last_gnss_.fix;
  if (p_.mode == NavMode::kRaw || p_.mode == NavMode::kExtrapolate) {
    out.valid = have_gnss_;
    if (have_gnss_) {
      out.t = last_gnss_.t_meas;
      out.p = last_gnss_.p;
      out.v = last_gnss_.v;
      // Carried forward to now with the sample's own velocity.
      if (p_.mode == NavMode::kExtrapolate) {
        out.p += std::max(t - last_gnss_.t_meas, 0.0) * last_gnss_.v;
        out.t = std::max(t, last_gnss_.t_meas);
      }
    } else {
      out.p = x0_.segment<3>(0);
      out.v = x0_.segment<3>(3);
    }
    return out;
  }
  if (hist_.empty()) {
    out.t = t;
    out.p = x0_.segment<3>(0);
    out.v = x0_.segment<3>(3);
    return out;
  }
  // Hold the last acceleration from the newest IMU time to t.
  const Entry& e = hist_.back();
  const double h = std::max(t - e.t, 0.0);
  const Vec3 a = e.R * (e.f - e.x.segment<3>(6)) + p_.g * Vec3::UnitZ();
  out.valid = true;
  out.t = t;
  out.p = e.x.segment<3>(0) + h * e.x.segment<3>(3) + 0.5 * h * h * a;
  out.v = e.x.segment<3>(3) + h * a;
  out.accel_bias = e.x.segment<3>(6);
  return out;
}

const Mat9& Navigation::covariance() const {
  return hist_.empty() ? P0_ : hist_.back().P;
}

}  // namespace slung
