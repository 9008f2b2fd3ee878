// Chapter 5 distributed kinematic control: wire angles, the load force, and convergence of
// (mu, l) from the Section 5.2.1 start configuration (every assignment of its three starts to
// the vehicles) and from 20 random ones, on the multibody engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "slung/control/controllers.hpp"
#include "slung/control/kinematic.hpp"
#include "slung/io/run.hpp"

using namespace slung;
using Eigen::Vector3d;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(Kinematic, WireAnglesAndLoadForce) {
  const double mu = 30 * kDeg, l = -100 * kDeg, d = 2.0;
  const Vector3d xbar =
      d * Vector3d(std::cos(mu) * std::cos(l), std::cos(mu) * std::sin(l), -std::sin(mu));
  const WireAngles a = wire_angles(xbar);
  EXPECT_NEAR(a.mu, mu, 1e-12);
  EXPECT_NEAR(a.l, l, 1e-12);
  EXPECT_NEAR(a.d, d, 1e-12);
  // (5.8): the pull points from the vehicle to the load, with the measured tension.
  const Vector3d f = load_force(3.0, a);
  EXPECT_LT((f - 3.0 * (-xbar / d)).norm(), 1e-12);
  // Directly above the load: no NaN, mu = 90 deg, the force straight down.
  const WireAngles v = wire_angles(Vector3d(0, 0, -2));
  EXPECT_NEAR(v.mu, std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(v.l, 0.0);
  EXPECT_LT((load_force(2.0, v) - Vector3d(0, 0, 2.0)).norm(), 1e-12);
  EXPECT_NEAR(wrap_angle(190 * kDeg), -170 * kDeg, 1e-12);
  EXPECT_NEAR(wrap_angle(-180 * kDeg), 180 * kDeg, 1e-12);
}

// The reference velocity moves mu and l toward their desired values (the l-frame signs).
TEST(Kinematic, ReferenceReducesAngleErrors) {
  KinematicParams p;
  p.mu_d = {45 * kDeg};
  p.l_d = {20 * kDeg};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 200; ++n) {
    const double mu = (45 + 40 * u(rng)) * kDeg, l = 180 * u(rng) * kDeg;
    KinematicInput in;
    in.wire.mu = mu;
    in.wire.l = l;
    in.wire.d = 2.0;
    KinematicVehicleState s;
    const Vector3d v = kinematic_reference(p, 0, s, in, 0.0, 0.01);
    // Move the vehicle a little along v, the load fixed: both errors shrink.
    const Vector3d xbar =
        2.0 * Vector3d(std::cos(mu) * std::cos(l), std::cos(mu) * std::sin(l), -std::sin(mu));
    const WireAngles a = wire_angles(xbar + 1e-4 * v);
    EXPECT_LE(std::abs(p.mu_d[0] - a.mu), std::abs(p.mu_d[0] - mu) + 1e-12);
    EXPECT_LE(std::abs(wrap_angle(p.l_d[0] - a.l)), std::abs(wrap_angle(p.l_d[0] - l)) + 1e-12);
  }
}

namespace {

scenario::Scenario formation() {
  return scenario::load_scenario(io::bundled_scenario_dir() + "/ch5_formation.yaml", {});
}

Vector3d place(double mu_deg, double l_deg, double d = 2.0) {
  const double mu = mu_deg * kDeg, l = l_deg * kDeg;
  return d * Vector3d(std::cos(mu) * std::cos(l), std::cos(mu) * std::sin(l), -std::sin(mu));
}

// Largest |mu - mu_d| or |l - l_d| (deg) at the end of a run from the given starts, and the
// number of cable snaps over its last 30 s (0 once the formation rests on taut cables).
struct FinalError {
  double deg = 0.0;
  long late_snaps = 0;
};

FinalError final_error(scenario::Scenario sc, const std::vector<std::pair<double, double>>& starts,
                       double duration) {
  sc.multibody.rates.duration = duration;
  for (std::size_t k = 0; k < starts.size(); ++k)
    sc.multibody.initial[k].p = place(starts[k].first, starts[k].second);
  MultibodySim sim(sc.multibody, 1);
  long snaps_before = 0;
  while (!sim.done()) {
    if (sim.state().t < duration - 30.0) snaps_before = sim.state().snaps;
    EXPECT_FALSE(sim.step().has_value());
  }
  FinalError r;
  for (int k = 0; k < sim.vehicles(); ++k) {
    const KinematicVehicleState& s =
        dynamic_cast<const KinematicController&>(sim.agent(k).controller()).state();
    r.deg = std::max({r.deg, std::abs(s.mu_err), std::abs(s.l_err)});
  }
  r.deg /= kDeg;
  r.late_snaps = sim.state().snaps - snaps_before;
  return r;
}

}  // namespace

// Every assignment of the three Section 5.2.1 starts to the vehicles converges within 1 deg, and
// no cable chatters at the end. (Three of them used to stop up to 2.3 deg short: a rigid cable
// that went slack in the transient could only come back through a snap at the end of a step, and
// each snap knocked the other cables slack, one snap per step for ever, with the IMU sample
// reading the snap's position correction; docs/seed-notes.md, Chapter 5.)
TEST(Kinematic, ConvergesFromEverySection521Start) {
  const std::vector<std::pair<double, double>> thesis{{30, -180}, {45, -60}, {60, 60}};
  const FinalError own = final_error(formation(), thesis, 30.0);
  std::printf("[measured] Section 5.2.1 start as in the thesis: final error %.5f deg\n", own.deg);
  EXPECT_LT(own.deg, 1.0);
  std::vector<std::pair<double, double>> starts = thesis;
  std::sort(starts.begin(), starts.end());
  double worst = 0;
  long snaps = 0;
  do {
    const FinalError e = final_error(formation(), starts, 90.0);
    EXPECT_LT(e.deg, 1.0) << "starts (" << starts[0].first << ", " << starts[0].second << "), ("
                          << starts[1].first << ", " << starts[1].second << "), ("
                          << starts[2].first << ", " << starts[2].second << ")";
    EXPECT_EQ(e.late_snaps, 0);
    worst = std::max(worst, e.deg);
    snaps = std::max(snaps, e.late_snaps);
  } while (std::next_permutation(starts.begin(), starts.end()));
  std::printf(
      "[measured] Section 5.2.1 starts, all 6 assignments: worst final error %.2e deg, cable snaps "
      "in the last 30 s %ld\n",
      worst, snaps);
  EXPECT_LT(worst, 1.0);
}

TEST(Kinematic, ConvergesFromRandomStarts) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> mu(25, 70), l(-180, 180);
  double worst = 0;
  long snaps = 0;
  int done = 0;
  while (done < 20) {
    std::vector<std::pair<double, double>> s;
    for (int k = 0; k < 3; ++k) s.emplace_back(mu(rng), l(rng));
    // Keep the vehicles at least 1 m apart at the start (no collision model here).
    bool ok = true;
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 3; ++b)
        ok = ok && (place(s[a].first, s[a].second) - place(s[b].first, s[b].second)).norm() > 1.0;
    if (!ok) continue;
    const FinalError e = final_error(formation(), s, 90.0);
    EXPECT_LT(e.deg, 1.0) << "random start " << done;
    EXPECT_EQ(e.late_snaps, 0) << "random start " << done;
    worst = std::max(worst, e.deg);
    snaps = std::max(snaps, e.late_snaps);
    ++done;
  }
  std::printf(
      "[measured] 20 random starts: worst final error %.2e deg, cable snaps in the last 30 s %ld\n",
      worst, snaps);
  EXPECT_LT(worst, 1.0);
}
