// Navigation filter on a synthetic 3D trajectory (a few m/s^2 of acceleration) with 10 Hz RTK
// GNSS delayed 200 ms and a noisy 100 Hz IMU: the fused estimate against the raw delayed
// sample, the code-GPS fallback during an RTK loss, covariance symmetric positive definite,
// the accelerometer bias estimate, raw mode and stale samples.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "slung/platform/navigation.hpp"

using namespace slung;

namespace {

// p = [3 sin 1.2t, 2.5 sin(0.9t + 0.5), -10 + sin t]: peak acceleration 4.3, 2.0, 1.0 m/s^2.
PlatformTruth trajectory(double t) {
  PlatformTruth x;
  x.p = Vec3(3.0 * std::sin(1.2 * t), 2.5 * std::sin(0.9 * t + 0.5), -10.0 + std::sin(t));
  x.v = Vec3(3.6 * std::cos(1.2 * t), 2.25 * std::cos(0.9 * t + 0.5), std::cos(t));
  x.a = Vec3(-4.32 * std::sin(1.2 * t), -2.025 * std::sin(0.9 * t + 0.5), -std::sin(t));
  x.R = rotation_zyx(0.15 * std::sin(0.8 * t), 0.12 * std::cos(0.6 * t), 0.3 * t);
  return x;
}

struct RunResult {
  double rms_fused = 0.0, rms_raw = 0.0;  // position error RMS (m) over the scored window
  Vec3 max_abs_fused = Vec3::Zero();      // largest position error per axis (m) in the window
  double rms_v_fused = 0.0;
  Vec3 bias_err = Vec3::Zero();  // estimated - true accelerometer bias at the end
  bool spd = true;               // P symmetric positive definite at every tick
  long ticks = 0;
};

struct Options {
  bool telemetry_attitude = false;  // rotate with the 25 Hz telemetry attitude, not the truth
  bool stamp_at_arrival = false;    // hand the filter t_meas = arrival time (no compensation)
  std::uint64_t seed = 1;
};

// Runs sensors + filter on the 100 Hz tick grid for `duration`, scoring [t0, t1).
RunResult run(const GnssParams& gp, const ImuParams& ip, const NavParams& np, double duration,
              double t0, double t1, const Options& o = {}) {
  const std::uint64_t seed = o.seed;
  const bool use_telemetry_attitude = o.telemetry_attitude;
  const double dt = 0.01;
  GnssReceiver gnss;
  gnss.init(gp, dt, seed);
  Imu imu;
  imu.init(ip, dt, seed + 100);
  Telemetry tel;
  tel.init(TelemetryParams{}, dt, seed + 200);
  Navigation nav;
  const PlatformTruth x0 = trajectory(0.0);
  nav.init(np, x0.p + Vec3(0.5, -0.5, 0.3), x0.v);
  GnssSample raw;
  bool have_raw = false;
  Mat3 R_tel = x0.R;
  RunResult r;
  double se_f = 0, se_r = 0, se_v = 0;
  const long steps = std::lround(duration / dt);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const PlatformTruth x = trajectory(t);
    TelemetrySample ts;
    if (tel.step(t, x, ts)) R_tel = rotation_zyx(ts.euler.x(), ts.euler.y(), ts.euler.z());
    ImuSample is;
    if (imu.step(t, x, is)) nav.imu(is.t_meas, is.f_b, use_telemetry_attitude ? R_tel : x.R);
    GnssSample gs;
    if (gnss.step(t, x, gs)) {
      GnssSample fed = gs;
      if (o.stamp_at_arrival) fed.t_meas = t;
      nav.gnss(fed);
      raw = gs;
      have_raw = true;
    }
    // Symmetric exactly; positive definite on the estimated states (b_a is held at zero with
    // zero covariance when the bias is not estimated).
    const Mat9& P = nav.covariance();
    if (!(P - P.transpose()).isZero(0.0)) r.spd = false;
    const double min_eig =
        np.estimate_bias
            ? Eigen::SelfAdjointEigenSolver<Mat9>(P, Eigen::EigenvaluesOnly).eigenvalues()(0)
            : Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(P.topLeftCorner<6, 6>(),
                                                                         Eigen::EigenvaluesOnly)
                  .eigenvalues()(0);
    if (!(min_eig > 0.0)) r.spd = false;
    if (t < t0 || t >= t1 || !have_raw) continue;
    const NavEstimate e = nav.estimate(t);
    const Vec3 ef = e.p - x.p;
    se_f += ef.squaredNorm();
    se_r += (raw.p - x.p).squaredNorm();
    se_v += (e.v - x.v).squaredNorm();
    r.max_abs_fused = r.max_abs_fused.cwiseMax(ef.cwiseAbs());
    ++r.ticks;
  }
  const double n = static_cast<double>(r.ticks);
  r.rms_fused = std::sqrt(se_f / n);
  r.rms_raw = std::sqrt(se_r / n);
  r.rms_v_fused = std::sqrt(se_v / n);
  r.bias_err = nav.estimate(duration).accel_bias - imu.accel_bias();
  return r;
}

ImuParams noisy_imu() {
  ImuParams p;  // 100 Hz, 0.05 m/s^2 white, 0.002 m/s^2/sqrt(s) random walk
  p.accel_bias0 = Vec3(0.08, -0.06, 0.1);
  return p;
}

}  // namespace

// RTK fix throughout: 10 Hz, 200 ms late. The fused position error RMS is at least 30 % below
// the raw delayed sample's.
TEST(NavFused, BeatsRawDelayedRtk) {
  const RunResult r = run(GnssParams{}, noisy_imu(), NavParams{}, 60.0, 10.0, 60.0);
  RecordProperty("rms_raw_m", std::to_string(r.rms_raw));
  RecordProperty("rms_fused_m", std::to_string(r.rms_fused));
  RecordProperty("rms_v_fused", std::to_string(r.rms_v_fused));
  EXPECT_GT(r.ticks, 4900);
  EXPECT_LT(r.rms_fused, 0.7 * r.rms_raw) << "fused " << r.rms_fused << " raw " << r.rms_raw;
  EXPECT_LT(r.rms_fused, 0.05);  // centimetre level: the delay is compensated
  EXPECT_GT(r.rms_raw, 0.3);     // the raw delayed sample lags a 3.6 m/s motion
  EXPECT_TRUE(r.spd);
}

// Same with the attitude from the 25 Hz, 20 ms late, 0.5 deg-noise telemetry instead of truth.
TEST(NavFused, TelemetryAttitudeStillBeatsRaw) {
  const RunResult r =
      run(GnssParams{}, noisy_imu(), NavParams{}, 60.0, 10.0, 60.0, {.telemetry_attitude = true});
  RecordProperty("rms_raw_m", std::to_string(r.rms_raw));
  RecordProperty("rms_fused_m", std::to_string(r.rms_fused));
  EXPECT_LT(r.rms_fused, 0.7 * r.rms_raw) << "fused " << r.rms_fused << " raw " << r.rms_raw;
  EXPECT_TRUE(r.spd);
}

// The roll-back/replay is what buys the accuracy: the same filter handed each sample as if it
// were taken on arrival is far worse, and the delayed filter is close to one fed by a
// zero-latency receiver.
TEST(NavFused, DelayCompensationMatters) {
  GnssParams gp;
  const RunResult good = run(gp, noisy_imu(), NavParams{}, 40.0, 10.0, 40.0);
  const RunResult naive =
      run(gp, noisy_imu(), NavParams{}, 40.0, 10.0, 40.0, {.stamp_at_arrival = true});
  gp.latency = 0.0;
  const RunResult ideal = run(gp, noisy_imu(), NavParams{}, 40.0, 10.0, 40.0);
  RecordProperty("rms_compensated_m", std::to_string(good.rms_fused));
  RecordProperty("rms_uncompensated_m", std::to_string(naive.rms_fused));
  RecordProperty("rms_zero_latency_m", std::to_string(ideal.rms_fused));
  EXPECT_LT(good.rms_fused, 0.5 * naive.rms_fused);
  EXPECT_LT(good.rms_fused, 1.5 * ideal.rms_fused + 0.005)
      << good.rms_fused << " vs zero-latency " << ideal.rms_fused;
}

// RTK lost for 40 s (code GPS, metre-level Gauss-Markov bias): on five seeds the fused
// estimate stays inside the code-GPS error bound 3 sqrt(sigma_b,i^2 + sigma_w^2) on each axis i,
// its RMS error is below the raw code-GPS sample's (the IMU, the GNSS velocity and the memory of
// the last RTK fix), and it recovers to centimetres after the fix returns.
TEST(NavFused, FallsBackToCodeGpsWhenRtkLost) {
  GnssParams gp;
  gp.intervals = {{20.0, 60.0, GnssFix::kLost}};
  const Vec3 bound =
      3.0 * (gp.code_bias_sigma.array().square() + gp.sigma_p_code * gp.sigma_p_code).sqrt();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const RunResult lost = run(gp, noisy_imu(), NavParams{}, 60.0, 20.0, 60.0, {.seed = seed});
    const std::string k = std::to_string(seed);
    RecordProperty("lost_rms_fused_m_seed" + k, std::to_string(lost.rms_fused));
    RecordProperty("lost_rms_raw_m_seed" + k, std::to_string(lost.rms_raw));
    RecordProperty("lost_max_over_bound_seed" + k,
                   std::to_string(lost.max_abs_fused.cwiseQuotient(bound).maxCoeff()));
    for (int i = 0; i < 3; ++i) EXPECT_LT(lost.max_abs_fused(i), bound(i)) << seed << " " << i;
    EXPECT_LT(lost.rms_fused, 0.8 * lost.rms_raw) << seed;
    EXPECT_TRUE(lost.spd);
    const RunResult back = run(gp, noisy_imu(), NavParams{}, 80.0, 70.0, 80.0, {.seed = seed});
    EXPECT_LT(back.rms_fused, 0.05) << seed;
  }
}

// A scripted sequence fix -> float -> lost -> fix with the IMU bias estimated: covariance
// symmetric positive definite at every tick, bias estimate close to the truth.
TEST(NavFused, CovarianceSymmetricPositiveDefiniteAndBias) {
  GnssParams gp;
  gp.intervals = {{15.0, 25.0, GnssFix::kFloat}, {30.0, 40.0, GnssFix::kLost}};
  const RunResult r = run(gp, noisy_imu(), NavParams{}, 90.0, 50.0, 90.0);
  EXPECT_TRUE(r.spd);
  EXPECT_LT(r.bias_err.norm(), 0.03) << r.bias_err.transpose();
  NavParams no_bias;
  no_bias.estimate_bias = false;
  const RunResult nb = run(gp, noisy_imu(), no_bias, 90.0, 50.0, 90.0);
  EXPECT_TRUE(nb.spd);
  RecordProperty("rms_with_bias_m", std::to_string(r.rms_fused));
  RecordProperty("rms_without_bias_m", std::to_string(nb.rms_fused));
  EXPECT_LT(r.rms_fused, nb.rms_fused);
}

TEST(NavParams, Validation) {
  EXPECT_EQ(validate(NavParams{}), "");
  NavParams p;
  p.history = 0.0;
  EXPECT_NE(validate(p), "");
  p = NavParams{};
  p.sigma_p_fix = 0.0;
  EXPECT_NE(validate(p), "");
  Navigation nav;
  EXPECT_THROW(nav.init(p, Vec3::Zero(), Vec3::Zero()), std::invalid_argument);
}

TEST(NavRaw, ReturnsLatestSampleAsIs) {
  NavParams np;
  np.mode = NavMode::kRaw;
  Navigation nav;
  nav.init(np, Vec3::Zero(), Vec3::Zero());
  EXPECT_FALSE(nav.estimate(0.0).valid);
  GnssSample s;
  s.t_meas = 1.3;
  s.fix = GnssFix::kFloat;
  s.p = Vec3(1, 2, 3);
  s.v = Vec3(-1, 0, 1);
  nav.imu(1.4, Vec3(0, 0, -9.81), Mat3::Identity());  // ignored in raw mode
  nav.gnss(s);
  const NavEstimate e = nav.estimate(1.5);
  EXPECT_TRUE(e.valid);
  EXPECT_EQ(e.t, 1.3);
  EXPECT_EQ(e.p, s.p);
  EXPECT_EQ(e.v, s.v);
  EXPECT_EQ(e.fix, GnssFix::kFloat);
}

// The 2016 on-board code's latency handling: the late sample carried forward with its own
// velocity, p + (t - t_meas) v, timed now; the velocity stays the sample's.
TEST(NavExtrapolate, CarriesTheLatestSampleForwardWithItsVelocity) {
  NavParams np;
  np.mode = NavMode::kExtrapolate;
  Navigation nav;
  nav.init(np, Vec3::Zero(), Vec3::Zero());
  EXPECT_FALSE(nav.estimate(0.0).valid);
  GnssSample s;
  s.t_meas = 1.3;
  s.fix = GnssFix::kFix;
  s.p = Vec3(1, 2, 3);
  s.v = Vec3(-1, 0.5, 2);
  nav.imu(1.4, Vec3(0, 0, -9.81), Mat3::Identity());  // ignored
  nav.gnss(s);
  const NavEstimate e = nav.estimate(1.5);
  EXPECT_TRUE(e.valid);
  EXPECT_DOUBLE_EQ(e.t, 1.5);
  EXPECT_NEAR((e.p - Vec3(1 - 0.2, 2 + 0.1, 3 + 0.4)).norm(), 0.0, 1e-12);
  EXPECT_EQ(e.v, s.v);
  EXPECT_EQ(e.fix, GnssFix::kFix);
  // Never carried backward.
  EXPECT_EQ(nav.estimate(1.2).p, s.p);
}

// A sample older than the history is ignored; one inside it is applied at its t_meas.
TEST(NavFused, StaleSamplesIgnored) {
  NavParams np;
  np.history = 0.3;
  Navigation nav;
  nav.init(np, Vec3::Zero(), Vec3::Zero());
  for (int k = 0; k <= 100; ++k) nav.imu(0.01 * k, Vec3(0, 0, -9.81), Mat3::Identity());
  GnssSample s;
  s.t_meas = 0.5;  // 0.5 s old, history 0.3 s
  s.p = Vec3(1, 0, 0);
  nav.gnss(s);
  EXPECT_EQ(nav.stale(), 1);
  EXPECT_EQ(nav.updates(), 0);
  EXPECT_EQ(nav.estimate(1.0).p, Vec3::Zero());
  s.t_meas = 0.8;
  nav.gnss(s);
  EXPECT_EQ(nav.updates(), 1);
  EXPECT_GT(nav.estimate(1.0).p.x(), 0.5);
}
