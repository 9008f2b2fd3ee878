// Sensor models measured against their configuration: sample rate and latency exact, noise std
// within 5 % over 10,000 samples, bias random-walk growth, quantisation step, scripted RTK
// fix states, determinism by seed, perfect profiles exact, battery drain against closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "slung/agent/vehicle_sensors.hpp"
#include "slung/platform/sensors.hpp"

using namespace slung;

namespace {

constexpr double kPi = std::numbers::pi;

// Running mean / standard deviation per component.
template <int N>
struct Stats {
  using V = Eigen::Matrix<double, N, 1>;
  V sum = V::Zero(), sq = V::Zero();
  long n = 0;
  void add(const V& x) {
    sum += x;
    sq += x.cwiseProduct(x);
    ++n;
  }
  V mean() const { return sum / static_cast<double>(n); }
  V std() const {
    const V m = mean();
    return ((sq / static_cast<double>(n) - m.cwiseProduct(m)) * static_cast<double>(n) /
            static_cast<double>(n - 1))
        .cwiseSqrt();
  }
};

// A truth that moves (so latency errors would show) but whose values at any t are known.
PlatformTruth moving_truth(double t) {
  PlatformTruth x;
  x.p = Vec3(3.0 * std::sin(0.5 * t), 2.0 * std::cos(0.3 * t), -10.0 + 0.5 * std::sin(t));
  x.v = Vec3(1.5 * std::cos(0.5 * t), -0.6 * std::sin(0.3 * t), 0.5 * std::cos(t));
  x.a = Vec3(-0.75 * std::sin(0.5 * t), -0.18 * std::cos(0.3 * t), -0.5 * std::sin(t));
  x.R = rotation_zyx(0.1 * std::sin(t), 0.15 * std::cos(0.7 * t), 0.4 * t);
  x.omega_b = Vec3(0.1 * std::cos(t), -0.1 * std::sin(0.7 * t), 0.4);
  x.wire_n = Vec3(0.2 * std::sin(t), 0.1 * std::cos(t), 1.0).normalized();
  x.tension = 10.0 + std::sin(2.0 * t);
  return x;
}

// Steps a sensor on the tick grid for `steps` ticks, collecting (delivery time, sample).
template <class Sensor, class Sample>
std::vector<std::pair<double, Sample>> run(Sensor& s, double dt, long steps,
                                           PlatformTruth (*truth)(double) = moving_truth) {
  std::vector<std::pair<double, Sample>> out;
  Sample smp;
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (s.step(t, truth(t), smp)) out.emplace_back(t, smp);
  }
  return out;
}

// Checks count, spacing and latency of delivered samples against period and latency.
template <class Sample>
void expect_timing(const std::vector<std::pair<double, Sample>>& got, double period, double latency,
                   double dt, long steps) {
  const double t_end = static_cast<double>(steps - 1) * dt;
  const double p = period > 0.0 ? period : dt;
  // Grid points j p with j p + latency <= t_end.
  const long expected = static_cast<long>(std::floor((t_end - latency) / p + 1e-9)) + 1;
  ASSERT_EQ(static_cast<long>(got.size()), expected);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].first - got[i].second.t_meas, latency, 1e-9) << i;
    EXPECT_NEAR(got[i].second.t_meas, static_cast<double>(i) * p, 1e-9) << i;
  }
}

}  // namespace

TEST(SensorsTiming, ValidationNamesNonMultiples) {
  EXPECT_EQ(validate_timing("gnss", 0.1, 0.2, 0.01), "");
  EXPECT_EQ(validate_timing("gnss", 0.0, 0.0, 0.001), "");
  EXPECT_NE(validate_timing("gnss", 0.015, 0.0, 0.01), "");
  EXPECT_NE(validate_timing("gnss", 0.1, 0.205, 0.01), "");
  EXPECT_NE(validate_timing("gnss", 0.1, -0.01, 0.01), "");
  EXPECT_NE(validate_timing("gnss", 0.1, 0.2, 0.0), "");
  EXPECT_NE(validate_timing("imu", 0.015, 0.0, 0.01).find("imu"), std::string::npos);
  GnssParams g;
  g.latency = 0.205;
  GnssReceiver r;
  EXPECT_THROW(r.init(g, 0.01, 1), std::invalid_argument);
  ImuParams i;
  i.period = 0.0125;
  EXPECT_NE(validate(i, 0.01), "");
  EXPECT_EQ(validate(ImuParams{}, 0.001), "");
}

TEST(SensorsTiming, RateAndLatencyExactForEverySensor) {
  for (const double dt : {0.01, 0.001}) {
    const long steps = static_cast<long>(std::lround(20.0 / dt)) + 1;
    GnssReceiver g;
    g.init(GnssParams{}, dt, 1);
    expect_timing(run<GnssReceiver, GnssSample>(g, dt, steps), 0.1, 0.2, dt, steps);
    Telemetry tm;
    tm.init(TelemetryParams{}, dt, 2);
    expect_timing(run<Telemetry, TelemetrySample>(tm, dt, steps), 0.04, 0.02, dt, steps);
    ImuParams ip;
    ip.latency = 0.03;
    Imu imu;
    imu.init(ip, dt, 3);
    expect_timing(run<Imu, ImuSample>(imu, dt, steps), 0.01, 0.03, dt, steps);
    GimbalParams gp;
    gp.period = 0.02;
    gp.latency = 0.05;
    GimbalEncoders ge;
    ge.init(gp, dt, 4);
    expect_timing(run<GimbalEncoders, GimbalSample>(ge, dt, steps), 0.02, 0.05, dt, steps);
    LoadCellParams lp;
    lp.latency = 0.01;
    LoadCell lc;
    lc.init(lp, dt, 5);
    expect_timing(run<LoadCell, LoadCellSample>(lc, dt, steps), 0.01, 0.01, dt, steps);
  }
}

// The sample is the truth at t_meas (not at delivery): with zero noise the delayed GNSS
// position equals the trajectory at t_meas and differs from it at the delivery time.
TEST(SensorsTiming, SampleIsTruthAtMeasurementTime) {
  GnssParams p = GnssParams::perfect();
  p.period = 0.1;
  p.latency = 0.2;
  GnssReceiver g;
  g.init(p, 0.01, 1);
  const auto got = run<GnssReceiver, GnssSample>(g, 0.01, 1001);
  ASSERT_GT(got.size(), 90u);
  double worst_meas = 0.0, worst_now = 0.0;
  for (const auto& [t, s] : got) {
    worst_meas = std::max(worst_meas, (s.p - moving_truth(s.t_meas).p).norm());
    worst_now = std::max(worst_now, (s.p - moving_truth(t).p).norm());
  }
  EXPECT_EQ(worst_meas, 0.0);
  EXPECT_GT(worst_now, 0.1);
}

TEST(SensorsPerfect, EveryTickExactTruth) {
  const double dt = 0.01;
  GnssReceiver g;
  g.init(GnssParams::perfect(), dt, 1);
  Telemetry tm;
  tm.init(TelemetryParams::perfect(), dt, 2);
  Imu imu;
  imu.init(ImuParams::perfect(), dt, 3);
  GimbalEncoders ge;
  ge.init(GimbalParams::perfect(), dt, 4);
  LoadCell lc;
  lc.init(LoadCellParams::perfect(), dt, 5);
  for (long k = 0; k < 500; ++k) {
    const double t = static_cast<double>(k) * dt;
    const PlatformTruth x = moving_truth(t);
    GnssSample gs;
    TelemetrySample ts;
    ImuSample is;
    GimbalSample gm;
    LoadCellSample ls;
    ASSERT_TRUE(g.step(t, x, gs));
    ASSERT_TRUE(tm.step(t, x, ts));
    ASSERT_TRUE(imu.step(t, x, is));
    ASSERT_TRUE(ge.step(t, x, gm));
    ASSERT_TRUE(lc.step(t, x, ls));
    EXPECT_EQ(gs.t_meas, t);
    EXPECT_EQ(gs.fix, GnssFix::kFix);
    EXPECT_EQ(gs.p, x.p);
    EXPECT_EQ(gs.v, x.v);
    EXPECT_EQ(ts.t_meas, t);
    EXPECT_EQ(ts.v, x.v);
    const Vec3 e = euler_zyx(x.R);
    EXPECT_EQ(ts.euler.head<2>(), e.head<2>());
    EXPECT_NEAR(ts.euler.z(), e.z(), 1e-12);
    EXPECT_EQ(is.f_b, specific_force(x.R, x.a, 9.81));
    EXPECT_EQ(is.omega_b, x.omega_b);
    EXPECT_EQ(gm.angles, gimbal_angles(x.R, x.wire_n));
    EXPECT_EQ(ls.tension, x.tension);
  }
}

TEST(SensorsImu, SpecificForceAtRestAndTilted) {
  // At rest the accelerometer reads -g along body z (the support force points up).
  const Vec3 f = specific_force(Mat3::Identity(), Vec3::Zero(), 9.81);
  EXPECT_NEAR((f - Vec3(0, 0, -9.81)).norm(), 0.0, 1e-15);
  // Pitched nose-up by 30 deg at rest: gravity appears on body x and z.
  const Mat3 R = rotation_zyx(0.0, kPi / 6.0, 0.0);
  const Vec3 ft = specific_force(R, Vec3::Zero(), 9.81);
  EXPECT_NEAR(ft.x(), 9.81 * std::sin(kPi / 6.0), 1e-12);
  EXPECT_NEAR(ft.z(), -9.81 * std::cos(kPi / 6.0), 1e-12);
  // Free fall reads zero.
  EXPECT_NEAR(specific_force(R, Vec3(0, 0, 9.81), 9.81).norm(), 0.0, 1e-12);
}

namespace {
PlatformTruth still_truth(double) {
  PlatformTruth x;
  x.p = Vec3(1, 2, -3);
  x.v = Vec3(0.5, -0.2, 0.1);
  x.R = rotation_zyx(0.1, -0.05, 1.0);
  x.omega_b = Vec3(0.01, 0.02, 0.03);
  x.wire_n = Vec3(0.1, -0.2, 1.0).normalized();
  x.tension = 12.0;
  return x;
}
}  // namespace

TEST(SensorsGnss, NoiseStdPerFixType) {
  const double dt = 0.1;
  for (const GnssFix fix : {GnssFix::kFix, GnssFix::kFloat}) {
    GnssParams p;
    p.latency = 0.0;
    p.default_fix = fix;
    GnssReceiver g;
    g.init(p, dt, 11);
    const auto got = run<GnssReceiver, GnssSample>(g, dt, 10000, still_truth);
    ASSERT_EQ(got.size(), 10000u);
    Stats<3> ep, ev;
    for (const auto& [t, s] : got) {
      EXPECT_EQ(s.fix, fix);
      ep.add(s.p - still_truth(t).p);
      ev.add(s.v - still_truth(t).v);
    }
    const double sp = fix == GnssFix::kFix ? p.sigma_p_fix : p.sigma_p_float;
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(ep.std()(i) / sp, 1.0, 0.05) << static_cast<int>(fix) << " axis " << i;
      EXPECT_NEAR(ev.std()(i) / p.sigma_v_rtk, 1.0, 0.05);
    }
    RecordProperty(fix == GnssFix::kFix ? "fix_std_ratio_x" : "float_std_ratio_x",
                   std::to_string(ep.std()(0) / sp));
  }
}

// Code GPS: error = Gauss-Markov bias + white noise. Over 4,000 receivers (different seeds), the
// error at one instant has the stationary std sqrt(sigma_b^2 + sigma_w^2) within 5 %, and the
// correlation between errors one time constant apart is sigma_b^2 e^-1 / (sigma_b^2 +
// sigma_w^2) within 0.04 (standard error ~0.01).
TEST(SensorsGnss, CodeGpsGaussMarkovBias) {
  GnssParams p;
  p.latency = 0.0;
  p.default_fix = GnssFix::kLost;
  p.code_bias_tau = 5.0;
  const double dt = 0.1;
  const long lag = static_cast<long>(std::lround(p.code_bias_tau / dt));
  Stats<3> e0, e1, prod;
  for (std::uint64_t seed = 1; seed <= 4000; ++seed) {
    GnssReceiver g;
    g.init(p, dt, seed);
    const auto got = run<GnssReceiver, GnssSample>(g, dt, 20 + lag + 1, still_truth);
    const Vec3 a = got[20].second.p - still_truth(0).p;
    const Vec3 b = got[static_cast<std::size_t>(20 + lag)].second.p - still_truth(0).p;
    e0.add(a);
    e1.add(b);
    prod.add(a.cwiseProduct(b));
  }
  for (int i = 0; i < 3; ++i) {
    const double sb = p.code_bias_sigma(i), sw = p.sigma_p_code;
    const double total = std::sqrt(sb * sb + sw * sw);
    EXPECT_NEAR(e0.std()(i) / total, 1.0, 0.05) << i;
    RecordProperty("code_std_ratio_" + std::to_string(i), std::to_string(e0.std()(i) / total));
    const double rho = (prod.mean()(i) - e0.mean()(i) * e1.mean()(i)) / (e0.std()(i) * e1.std()(i));
    EXPECT_NEAR(rho, sb * sb * std::exp(-1.0) / (total * total), 0.04) << i;
    RecordProperty("code_corr_at_tau_" + std::to_string(i),
                   std::to_string(rho) + " expected " +
                       std::to_string(sb * sb * std::exp(-1.0) / (total * total)));
  }
}

TEST(SensorsGnss, ScriptedRtkLossAndFloat) {
  GnssParams p;
  p.intervals = {{10.0, 20.0, GnssFix::kFloat}, {30.0, 45.0, GnssFix::kLost}};
  EXPECT_EQ(gnss_fix_at(p, 9.99), GnssFix::kFix);
  EXPECT_EQ(gnss_fix_at(p, 10.0), GnssFix::kFloat);
  EXPECT_EQ(gnss_fix_at(p, 20.0), GnssFix::kFix);
  EXPECT_EQ(gnss_fix_at(p, 44.9), GnssFix::kLost);
  GnssReceiver g;
  g.init(p, 0.01, 7);
  const auto got = run<GnssReceiver, GnssSample>(g, 0.01, 6000);
  double max_fix = 0.0, max_lost = 0.0;
  long lost = 0;
  for (const auto& [t, s] : got) {
    ASSERT_EQ(s.fix, gnss_fix_at(p, s.t_meas));
    const double e = (s.p - moving_truth(s.t_meas).p).norm();
    if (s.fix == GnssFix::kFix) max_fix = std::max(max_fix, e);
    if (s.fix == GnssFix::kLost) {
      max_lost = std::max(max_lost, e);
      ++lost;
    }
  }
  EXPECT_EQ(lost, 150);
  EXPECT_LT(max_fix, 5 * p.sigma_p_fix * std::sqrt(3.0));
  EXPECT_GT(max_lost, 0.5);  // metre-level code GPS
}

TEST(SensorsTelemetry, NoiseStd) {
  TelemetryParams p;
  p.latency = 0.0;
  Telemetry tm;
  tm.init(p, 0.04, 3);
  const auto got = run<Telemetry, TelemetrySample>(tm, 0.04, 10000, still_truth);
  ASSERT_EQ(got.size(), 10000u);
  Stats<3> ea, ev;
  const Vec3 e = euler_zyx(still_truth(0).R);
  for (const auto& [t, s] : got) {
    ea.add(s.euler - e);
    ev.add(s.v - still_truth(t).v);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ea.std()(i) / p.sigma_att, 1.0, 0.05) << i;
    RecordProperty("att_std_ratio_" + std::to_string(i), std::to_string(ea.std()(i) / p.sigma_att));
    EXPECT_NEAR(ev.std()(i) / p.sigma_v, 1.0, 0.05) << i;
  }
}

TEST(SensorsTelemetry, YawWrapped) {
  TelemetryParams p = TelemetryParams::perfect();
  p.sigma_att = 0.05;
  Telemetry tm;
  tm.init(p, 0.01, 9);
  PlatformTruth x;
  x.R = rotation_zyx(0, 0, kPi - 0.01);
  TelemetrySample s;
  for (int k = 0; k < 2000; ++k) {
    ASSERT_TRUE(tm.step(0.01 * k, x, s));
    EXPECT_GE(s.euler.z(), -kPi);
    EXPECT_LT(s.euler.z(), kPi);
  }
}

TEST(SensorsImu, WhiteNoiseStd) {
  ImuParams p;
  p.accel_bias_rw = p.gyro_bias_rw = 0.0;
  p.accel_bias0 = Vec3(0.1, -0.2, 0.05);
  Imu imu;
  imu.init(p, 0.01, 5);
  const auto got = run<Imu, ImuSample>(imu, 0.01, 10000, still_truth);
  Stats<3> ea, eg;
  const PlatformTruth x = still_truth(0);
  for (const auto& [t, s] : got) {
    ea.add(s.f_b - specific_force(x.R, x.a, p.g));
    eg.add(s.omega_b - x.omega_b);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ea.std()(i) / p.accel_sigma, 1.0, 0.05) << i;
    RecordProperty("accel_std_ratio_" + std::to_string(i),
                   std::to_string(ea.std()(i) / p.accel_sigma));
    RecordProperty("gyro_std_ratio_" + std::to_string(i),
                   std::to_string(eg.std()(i) / p.gyro_sigma));
    EXPECT_NEAR(eg.std()(i) / p.gyro_sigma, 1.0, 0.05) << i;
    // Constant bias shows as the mean (standard error sigma / 100).
    EXPECT_NEAR(ea.mean()(i), p.accel_bias0(i), 4 * p.accel_sigma / 100.0) << i;
  }
}

// Random walk: over 400 IMUs the bias variance after T is rw^2 T (to 15 %, ~4 standard errors
// for 1,200 axis samples), and after T/2 half of that.
TEST(SensorsImu, BiasRandomWalkGrowth) {
  ImuParams p;
  p.accel_bias_rw = 0.01;
  p.gyro_bias_rw = 0.001;
  const double dt = 0.01, T = 40.0;
  const long n = static_cast<long>(std::lround(T / dt));
  double va_half = 0, va = 0, vg = 0;
  long m = 0;
  for (std::uint64_t seed = 100; seed < 500; ++seed) {
    Imu imu;
    imu.init(p, dt, seed);
    ImuSample s;
    const PlatformTruth x;
    for (long k = 0; k < n; ++k) {
      imu.step(static_cast<double>(k) * dt, x, s);
      if (k == n / 2 - 1) va_half += imu.accel_bias().squaredNorm();
    }
    va += imu.accel_bias().squaredNorm();
    vg += imu.gyro_bias().squaredNorm();
    m += 3;
  }
  va /= static_cast<double>(m);
  vg /= static_cast<double>(m);
  va_half /= static_cast<double>(m);
  EXPECT_NEAR(va / (p.accel_bias_rw * p.accel_bias_rw * T), 1.0, 0.15);
  EXPECT_NEAR(vg / (p.gyro_bias_rw * p.gyro_bias_rw * T), 1.0, 0.15);
  EXPECT_NEAR(va_half / va, 0.5, 0.1);
  RecordProperty("accel_rw_var_ratio",
                 std::to_string(va / (p.accel_bias_rw * p.accel_bias_rw * T)));
  RecordProperty("gyro_rw_var_ratio", std::to_string(vg / (p.gyro_bias_rw * p.gyro_bias_rw * T)));
  RecordProperty("half_time_var_ratio", std::to_string(va_half / va));
}

TEST(SensorsGimbal, AnglesRoundTripAndConvention) {
  // Straight below a level vehicle: both angles zero.
  EXPECT_NEAR(gimbal_angles(Mat3::Identity(), Vec3::UnitZ()).norm(), 0.0, 1e-15);
  // Wire swung forward (+x body) -> beta > 0; swung to the right (+y body) -> alpha < 0.
  EXPECT_GT(gimbal_angles(Mat3::Identity(), Vec3(0.3, 0, 1).normalized()).y(), 0.0);
  EXPECT_LT(gimbal_angles(Mat3::Identity(), Vec3(0, 0.3, 1).normalized()).x(), 0.0);
  // Hanging straight down in {n} under a vehicle rolled by phi: alpha = -phi, beta = 0.
  const Vec2 a = gimbal_angles(rotation_zyx(0.2, 0.0, 0.7), Vec3::UnitZ());
  EXPECT_NEAR(a.x(), -0.2, 1e-12);
  EXPECT_NEAR(a.y(), 0.0, 1e-12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const Mat3 R = rotation_zyx(0.5 * u(rng), 0.5 * u(rng), 3.0 * u(rng));
    const Vec2 ang(1.2 * u(rng), 1.2 * u(rng));
    const Vec3 w = wire_direction(R, ang);
    EXPECT_NEAR(w.norm(), 1.0, 1e-12);
    EXPECT_NEAR((gimbal_angles(R, w) - ang).norm(), 0.0, 1e-12);
    const Vec3 q(u(rng), u(rng), 1.0 + std::abs(u(rng)));
    EXPECT_NEAR((wire_direction(R, gimbal_angles(R, q)) - q.normalized()).norm(), 0.0, 1e-12);
  }
}

TEST(SensorsGimbal, QuantisationAndNoise) {
  GimbalParams p;
  p.sigma = 0.0;
  const double q = gimbal_step(p);
  EXPECT_DOUBLE_EQ(q, 2.0 * kPi / 4096.0);
  GimbalEncoders ge;
  ge.init(p, 0.01, 1);
  const auto got = run<GimbalEncoders, GimbalSample>(ge, 0.01, 3000);
  double worst = 0.0;
  for (const auto& [t, s] : got) {
    const Vec2 truth = gimbal_angles(moving_truth(t).R, moving_truth(t).wire_n);
    for (int i = 0; i < 2; ++i) {
      const double r = s.angles(i) / q;
      EXPECT_NEAR(r, std::round(r), 1e-9);
      worst = std::max(worst, std::abs(s.angles(i) - truth(i)));
    }
  }
  EXPECT_LE(worst, 0.5 * q + 1e-12);
  EXPECT_GT(worst, 0.4 * q);  // the full half-step is reached on a moving wire
  // Noise, then quantisation: error std sqrt(sigma^2 + q^2 / 12).
  for (const int bits : {0, 12}) {
    GimbalParams pn;
    pn.bits = bits;
    GimbalEncoders gn;
    gn.init(pn, 0.01, 2);
    const auto gs = run<GimbalEncoders, GimbalSample>(gn, 0.01, 10000);
    Stats<2> e;
    for (const auto& [t, s] : gs)
      e.add(s.angles - gimbal_angles(moving_truth(t).R, moving_truth(t).wire_n));
    const double qs = gimbal_step(pn);
    const double expect = std::sqrt(pn.sigma * pn.sigma + qs * qs / 12.0);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(e.std()(i) / expect, 1.0, 0.05) << bits;
      RecordProperty("gimbal_std_ratio_bits" + std::to_string(bits) + "_" + std::to_string(i),
                     std::to_string(e.std()(i) / expect));
    }
  }
}

TEST(SensorsLoadCell, NoiseBiasQuantisation) {
  LoadCellParams p;
  p.bias0 = 0.3;
  p.resolution = 0.02;
  p.sigma = 0.1;
  LoadCell lc;
  lc.init(p, 0.01, 4);
  const auto got = run<LoadCell, LoadCellSample>(lc, 0.01, 10000);
  Stats<1> e;
  for (const auto& [t, s] : got) {
    const double r = s.tension / p.resolution;
    EXPECT_NEAR(r, std::round(r), 1e-9);
    e.add(Eigen::Matrix<double, 1, 1>(s.tension - moving_truth(t).tension));
  }
  const double expect = std::sqrt(p.sigma * p.sigma + p.resolution * p.resolution / 12.0);
  EXPECT_NEAR(e.std()(0) / expect, 1.0, 0.05);
  RecordProperty("loadcell_std_ratio", std::to_string(e.std()(0) / expect));
  RecordProperty("loadcell_mean_minus_bias", std::to_string(e.mean()(0) - p.bias0));
  EXPECT_NEAR(e.mean()(0), p.bias0, 4 * expect / 100.0);
  // Random walk of the bias: variance rw^2 T over 300 cells.
  LoadCellParams pr = LoadCellParams::perfect();
  pr.bias_rw = 0.05;
  double v = 0.0;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    LoadCell c;
    c.init(pr, 0.01, seed);
    run<LoadCell, LoadCellSample>(c, 0.01, 2000);
    v += c.bias() * c.bias();
  }
  EXPECT_NEAR(v / 300.0 / (pr.bias_rw * pr.bias_rw * 20.0), 1.0, 0.25);
  RecordProperty("loadcell_rw_var_ratio",
                 std::to_string(v / 300.0 / (pr.bias_rw * pr.bias_rw * 20.0)));
}

TEST(SensorsDeterminism, SameSeedIdenticalDifferentSeedDiffers) {
  GnssParams gp;
  gp.intervals = {{5.0, 10.0, GnssFix::kLost}};
  auto gnss = [&](std::uint64_t seed) {
    GnssReceiver g;
    g.init(gp, 0.01, seed);
    return run<GnssReceiver, GnssSample>(g, 0.01, 1500);
  };
  auto imu = [](std::uint64_t seed) {
    Imu i;
    i.init(ImuParams{}, 0.01, seed);
    return run<Imu, ImuSample>(i, 0.01, 1500);
  };
  auto gim = [](std::uint64_t seed) {
    GimbalEncoders g;
    g.init(GimbalParams{}, 0.01, seed);
    return run<GimbalEncoders, GimbalSample>(g, 0.01, 1500);
  };
  auto tel = [](std::uint64_t seed) {
    Telemetry t;
    t.init(TelemetryParams{}, 0.01, seed);
    return run<Telemetry, TelemetrySample>(t, 0.01, 1500);
  };
  auto cell = [](std::uint64_t seed) {
    LoadCell c;
    c.init(LoadCellParams{}, 0.01, seed);
    return run<LoadCell, LoadCellSample>(c, 0.01, 1500);
  };
  const auto g1 = gnss(42), g2 = gnss(42), g3 = gnss(43);
  const auto i1 = imu(42), i2 = imu(42), i3 = imu(43);
  const auto m1 = gim(42), m2 = gim(42), m3 = gim(43);
  const auto t1 = tel(42), t2 = tel(42), t3 = tel(43);
  const auto c1 = cell(42), c2 = cell(42), c3 = cell(43);
  ASSERT_EQ(g1.size(), g3.size());
  bool gd = false, id = false, md = false, td = false, cd = false;
  for (std::size_t k = 0; k < g1.size(); ++k) {
    EXPECT_EQ(g1[k].second.p, g2[k].second.p);
    EXPECT_EQ(g1[k].second.v, g2[k].second.v);
    gd = gd || g1[k].second.p != g3[k].second.p;
  }
  for (std::size_t k = 0; k < i1.size(); ++k) {
    EXPECT_EQ(i1[k].second.f_b, i2[k].second.f_b);
    EXPECT_EQ(i1[k].second.omega_b, i2[k].second.omega_b);
    id = id || i1[k].second.f_b != i3[k].second.f_b;
  }
  for (std::size_t k = 0; k < m1.size(); ++k) {
    EXPECT_EQ(m1[k].second.angles, m2[k].second.angles);
    md = md || m1[k].second.angles != m3[k].second.angles;
  }
  for (std::size_t k = 0; k < t1.size(); ++k) {
    EXPECT_EQ(t1[k].second.euler, t2[k].second.euler);
    td = td || t1[k].second.euler != t3[k].second.euler;
  }
  for (std::size_t k = 0; k < c1.size(); ++k) {
    EXPECT_EQ(c1[k].second.tension, c2[k].second.tension);
    cd = cd || c1[k].second.tension != c3[k].second.tension;
  }
  EXPECT_TRUE(gd && id && md && td && cd);
}

// Hover at constant thrust: the simulated time to reach the low threshold agrees with the
// closed-form integral of V(soc); power from momentum theory checked by hand numbers.
TEST(SensorsBattery, DrainMatchesClosedForm) {
  BatteryParams p;
  const double T = 3.0 * 9.81;
  // P = T^1.5 / sqrt(2 rho A) / eta + P_av = 159.6 / 1.0547 / 0.6 + 10.
  EXPECT_NEAR(battery_power(p, T), std::pow(T, 1.5) / std::sqrt(2 * 1.225 * 0.454) / 0.6 + 10.0,
              1e-9);
  EXPECT_NEAR(battery_power(p, T), 262.2, 0.5);
  EXPECT_EQ(battery_power(p, -5.0), p.avionics_power);
  BatteryState s;
  battery_init(p, s);
  EXPECT_DOUBLE_EQ(s.voltage, p.v_full);
  const double dt = 0.01;
  double t = 0.0;
  while (!battery_low(p, s)) {
    battery_step(p, s, T, dt);
    t += dt;
    ASSERT_LT(t, 1e5);
  }
  const double expected = battery_time_to(p, T, 1.0, p.low_soc);
  EXPECT_NEAR(t / expected, 1.0, 1e-3);
  EXPECT_NEAR(s.used_ah, (1.0 - p.low_soc) * p.capacity_ah, 1e-3);
  EXPECT_NEAR(s.voltage, p.v_empty + (p.v_full - p.v_empty) * s.soc, 1e-12);
  EXPECT_NEAR(s.current, s.power / (p.v_empty + (p.v_full - p.v_empty) * (s.soc + 1e-9)), 0.01);
  EXPECT_TRUE(battery_below(s, 0.3));
  EXPECT_FALSE(battery_below(s, 0.1));
  RecordProperty("hover_minutes_to_20pct", std::to_string(t / 60.0));
}

// Section 8.4.2: the autopilot's telemetry (25 Hz, 30 ms late) carries its own velocity
// estimate. With sensors.nav.velocity autopilot the vehicle's velocity is that newest sample,
// at most one telemetry period plus its latency old; the navigation's (raw RTK) is at least
// the RTK latency old. The position stays the navigation's.
TEST(SensorsVehicle, VelocityFromTheAutopilotIsTheTelemetrysNewest) {
  const double dt = 0.001, a = 2.0;  // truth: v = a t along x
  auto truth = [&](double t) {
    PlatformTruth x;
    x.v = Vec3(a * t, 0.0, 0.0);
    x.p = Vec3(0.5 * a * t * t, 0.0, -5.0);
    x.a = Vec3(a, 0.0, 0.0);
    return x;
  };
  VehicleSensorParams p;
  p.perfect = false;
  p.gnss.sigma_p_fix = 0.0;
  p.gnss.sigma_v_rtk = 0.0;
  p.telemetry.sigma_v = 0.0;
  p.telemetry.sigma_att = 0.0;
  p.telemetry.latency = 0.03;
  p.nav.mode = NavMode::kRaw;
  VehicleSensorParams q = p;
  q.velocity_from_autopilot = true;
  ASSERT_EQ(validate(p, dt), "");
  VehicleSensors nav, ap;
  nav.init(p, dt, 7, truth(0).p, truth(0).v);
  ap.init(q, dt, 7, truth(0).p, truth(0).v);
  double worst_ap = 0.0, best_nav = 1e9;
  for (long n = 0; n <= 5000; ++n) {
    const double t = static_cast<double>(n) * dt;
    nav.sense(t, truth(t), true);
    ap.sense(t, truth(t), true);
    if (t < 1.0) continue;
    // Age of each velocity: v = a (t - age).
    const double age_ap = t - ap.measurement().v.x() / a;
    const double age_nav = t - nav.measurement().v.x() / a;
    worst_ap = std::max(worst_ap, age_ap);
    best_nav = std::min(best_nav, age_nav);
    EXPECT_EQ(ap.measurement().p, nav.measurement().p) << "t = " << t;
  }
  EXPECT_LE(worst_ap, p.telemetry.latency + p.telemetry.period + 1.5 * dt);
  EXPECT_GT(worst_ap, p.telemetry.latency - 1.5 * dt);
  EXPECT_GE(best_nav, p.gnss.latency - 1.5 * dt);
}
