// The data paths from a vehicle's sensors and radio to the law that acts on them (issue: tests
// that catch a wrong number). Each controller must act on what its agent estimates and on what
// its radio delivered, never on the truth:
//   - the single-lift controller (Ch. 3) on its navigation estimate: with the GNSS scripted to a
//     constant code-GPS bias, the true position is offset by the estimate's error;
//   - each passivity vehicle (Ch. 7) on the neighbours' broadcasts as the radio delivered them:
//     its edge view is its own estimate against the latest delivered message (latency, TDMA
//     slots), frozen over an outage;
//   - each path-following vehicle (Ch. 6) on the (gamma, gamma') its neighbours sent, one
//     latency late;
//   - each net-carrying multirotor (Ch. 8) on the other's broadcast extrapolated over its age.
// The expected deliveries are computed here from the radio's specification (links.hpp), not by
// the network code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

#include "slung/control/controllers.hpp"
#include "slung/control/net_recovery_controller.hpp"
#include "slung/io/run.hpp"
#include "slung/io/session.hpp"
#include "slung/world/multibody_sim.hpp"
#include "slung/world/recovery_sim.hpp"

using namespace slung;

namespace {

scenario::Scenario load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return scenario::load_scenario(io::bundled_scenario_dir() + "/" + name + ".yaml", sets);
}

// One broadcast as the sender made it: its time and what it said.
struct Sent {
  double t = 0.0;
  Vec3 p = Vec3::Zero(), v = Vec3::Zero();
  double gamma = 0.0, gamma_dot = 0.0;
};

// When a message sent at t by `node` arrives (links.hpp): TDMA waits for the sender's next slot
// start t_tx >= t of the frame slot x nodes, then the latency; lost when t_tx is in an outage.
struct RadioSpec {
  double latency = 0.0, slot = 0.0;
  int nodes = 1;
  std::vector<LinkOutage> outages;
  double t_tx(int node, double t) const {
    if (slot <= 0.0) return t;
    const double frame = slot * nodes, offset = slot * node;
    return offset + std::ceil((t - offset) / frame - 1e-9) * frame;
  }
  bool lost(int node, double t) const {
    const double tx = t_tx(node, t);
    for (const LinkOutage& o : outages)
      if (tx >= o.start - 1e-9 && tx < o.end - 1e-9) return true;  // links.cpp's time tolerance
    return false;
  }
  double arrival(int node, double t) const { return t_tx(node, t) + latency; }
};

RadioSpec radio_of(const NetworkParams& n) {
  RadioSpec r;
  r.nodes = n.nodes;
  r.slot = n.slot;
  if (!n.links.empty()) {
    r.latency = n.links[0].latency;
    r.outages = n.links[0].outages;
    for (const LinkParams& l : n.links) {
      EXPECT_EQ(l.latency, r.latency) << "the test assumes one latency on every link";
      EXPECT_EQ(l.loss, 0.0) << "the test assumes no random loss";
    }
  }
  return r;
}

// The newest message from `node` delivered by time t (nullptr: none yet).
const Sent* latest(const std::deque<Sent>& sent, const RadioSpec& r, int node, double t) {
  for (auto it = sent.rbegin(); it != sent.rend(); ++it)
    if (r.arrival(node, it->t) <= t + 1e-9 && !r.lost(node, it->t)) return &*it;
  return nullptr;
}

// Steps sim to its end. At each control tick, broadcast(t) runs after the tick's sensing and
// radio, when each agent's measurement is what it is about to publish, and check(t) after the
// agents' updates, when each controller's view is what its law acted on.
template <class Sim, class Broadcast, class Check>
void fly(Sim& sim, Broadcast broadcast, Check check) {
  const long every = sim.plant().dividers().control_every;
  while (!sim.done()) {
    const bool control = sim.state().tick % every == 0;
    const double t = sim.plant().time();
    sim.begin_tick();
    if (control) broadcast(t);
    ASSERT_FALSE(sim.step().has_value());
    if (control) check(t);
  }
}

// What vehicles 0..n-1 broadcast at t: their navigation state (Controller::publish).
template <class Sim>
void states(const Sim& sim, int n, double t, std::vector<std::deque<Sent>>& sent) {
  for (int k = 0; k < n; ++k) {
    const VehicleMeasurement& m = sim.agent(k).measurement();
    sent[static_cast<std::size_t>(k)].push_back({t, m.p, m.v});
  }
}

}  // namespace

// Ch. 3: the GNSS loses RTK at 30 s, for the last 20 s of the run, and outputs the code-GPS
// solution with a constant bias (std 0.5 m per axis, no white part, correlation time 1e9 s); the
// controller acts on the fused estimate (ch3_step_rtk_fused), which follows the biased solution.
// Over the last 10 s the estimate tracks the reference within centimetres, so the true position
// sits off the reference by minus the estimate's error (about a metre here). (The raw-navigation
// case, ch3_step_rtk, is marginally stable and does not survive a step of the GNSS bias.)
TEST(DataPaths, SingleLiftActsOnItsNavigationEstimate) {
  const auto sc =
      load("ch3_step_rtk_fused",
           {"sim.duration=50", "sensors.gnss.sigma_p_code=0", "sensors.gnss.code_bias_tau=1e9",
            "sensors.gnss.code_bias_sigma=[0.5,0.5,0.5]",
            "sensors.gnss.intervals=[{start: 30, end: 60, fix: lost}]"});
  io::RunSession run(sc);
  io::RunOptions opt;
  opt.write_files = false;
  const io::RunResult res = run.finish(opt);
  ASSERT_TRUE(res.ok) << res.error;
  const io::Series& s = run.series();
  Vec3 e_nav = Vec3::Zero(), off = Vec3::Zero(), track = Vec3::Zero();
  double worst = 0.0;
  int n = 0;
  const std::vector<double>& t = s["t"];
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 40.0 || t[i] >= 50.0) continue;
    Vec3 p, nav, ref;
    for (int c = 0; c < 3; ++c) {
      const char* ax[] = {".x", ".y", ".z"};
      p(c) = s[std::string("uav1.p") + ax[c]][i];
      nav(c) = s[std::string("uav1.nav.p") + ax[c]][i];
      ref(c) = s[std::string("ref.p") + ax[c]][i];
    }
    e_nav += nav - p;
    off += p - ref;
    track += nav - ref;
    worst = std::max(worst, (nav - ref).norm());
    ++n;
  }
  ASSERT_GT(n, 100);
  e_nav /= n;
  off /= n;
  track /= n;
  std::printf(
      "[measured] ch3_step_rtk_fused, code GPS 40-50 s: estimate error (%.3f, %.3f, %.3f) m, "
      "true offset from the reference (%.3f, %.3f, %.3f) m, estimate - reference mean "
      "%.4f m, max %.3f m\n",
      e_nav.x(), e_nav.y(), e_nav.z(), off.x(), off.y(), off.z(), track.norm(), worst);
  // The bias is real (seed 1: |b| about 1 m) ...
  EXPECT_GT(e_nav.norm(), 0.5);
  // ... and the vehicle carries it: p - r = -(estimate error) within 5 cm.
  EXPECT_LT((off + e_nav).norm(), 0.05);
  EXPECT_LT(track.norm(), 0.05);
}

// Ch. 7: ch7_design2_outage (TDMA, 20 ms latency, 10 ms slots, a 0.3 s outage of every link at
// 30 s). At every control update, each vehicle's heard position and velocity of each other vehicle
// are bit for bit the newest broadcast the radio specification delivers by then, and its edge
// views are its own estimate against them; over the outage the silent edges stay frozen.
TEST(DataPaths, PassivityEdgeViewIsExactlyWhatTheRadioDelivered) {
  const auto sc = load("ch7_design2_outage", {"sim.duration=33"});
  MultibodySim sim(sc.multibody, sc.seed);
  const RadioSpec radio = radio_of(sc.multibody.links);
  ASSERT_GT(radio.latency, 0.0);
  ASSERT_GT(radio.slot, 0.0);
  ASSERT_EQ(radio.outages.size(), 1u);
  const int nu = sim.vehicles();
  const auto& edges =
      dynamic_cast<const PassivitySpec&>(*sc.multibody.controller).params.graph.edges;
  std::vector<std::deque<Sent>> sent(static_cast<std::size_t>(nu));
  long checked = 0, frozen = 0, mismatched = 0;
  double max_age = 0.0, min_age = 1e9;
  std::vector<Vec3> heard_before(static_cast<std::size_t>(nu * nu), Vec3::Zero());
  const auto check = [&](double t) {
    if (t < 1.0) return;
    for (int u = 0; u < nu; ++u) {
      const auto& pc = dynamic_cast<const PassivityController&>(sim.agent(u).controller());
      const Sent& me = sent[static_cast<std::size_t>(u)].back();
      for (int j = 0; j < nu; ++j) {
        if (j == u) continue;
        const Sent* want = latest(sent[static_cast<std::size_t>(j)], radio, j, t);
        ASSERT_NE(want, nullptr);
        const bool same = pc.heard_p(j) == want->p && pc.heard_v(j) == want->v;
        if (!same && ++mismatched <= 3)
          ADD_FAILURE() << "t = " << t << ": uav" << u + 1 << " heard uav" << j + 1 << " at "
                        << pc.heard_p(j).transpose() << ", the radio delivered "
                        << want->p.transpose() << " (sent at " << want->t << ")";
        const double age = t - want->t;
        max_age = std::max(max_age, age);
        min_age = std::min(min_age, age);
        Vec3& before = heard_before[static_cast<std::size_t>(u * nu + j)];
        if (t > 30.0 + radio.latency + 0.05 && t < 30.3 + radio.latency - 0.01) {
          // Inside the outage (shifted by the latency): nothing new arrives.
          EXPECT_EQ(pc.heard_p(j), before) << "t = " << t << ": a silent edge moved";
          ++frozen;
        }
        before = pc.heard_p(j);
        ++checked;
      }
      for (std::size_t e = 0; e < edges.size(); ++e) {
        const auto [h, tl] = edges[e];
        if (h != u && tl != u) continue;
        const int other = h == u ? tl : h;
        const Vec3 z = h == u ? Vec3(me.p - pc.heard_p(other)) : Vec3(pc.heard_p(other) - me.p);
        const Vec3 zd = h == u ? Vec3(me.v - pc.heard_v(other)) : Vec3(pc.heard_v(other) - me.v);
        EXPECT_EQ(pc.edge(e), z) << "t = " << t << ": uav" << u + 1 << " edge " << e;
        EXPECT_EQ(pc.edge_rate(e), zd) << "t = " << t << ": uav" << u + 1 << " edge " << e;
      }
    }
  };
  fly(
      sim, [&](double t) { states(sim, nu, t, sent); }, check);
  std::printf(
      "[measured] ch7_design2_outage: %ld heard states checked (%ld inside the outage), "
      "message age at use %.3f-%.3f s, %ld mismatches\n",
      checked, frozen, min_age, max_age, mismatched);
  EXPECT_EQ(mismatched, 0);
  EXPECT_GT(frozen, 6 * 5);
  // The radio's delay is felt: at least the latency, at most latency + a TDMA frame + the
  // outage.
  EXPECT_GE(min_age, radio.latency - 1e-9);
  EXPECT_LE(max_age, radio.latency + radio.slot * radio.nodes + 0.3 + 0.034);
}

// Ch. 6: ch6_circle over a radio with 50 ms latency. At every control update each vehicle's
// neighbour view (gamma_j, gamma_j') is bit for bit what neighbour j broadcast at the start of
// its control period, 50 ms (rounded up to a control tick) earlier.
TEST(DataPaths, PathFollowingCoordinatesOnTheGammasItHeard) {
  const auto sc = load("ch6_circle", {"sim.duration=20", "links.type=radio", "links.latency=0.05"});
  MultibodySim sim(sc.multibody, sc.seed);
  const RadioSpec radio = radio_of(sc.multibody.links);
  ASSERT_EQ(radio.latency, 0.05);
  const int nu = sim.vehicles();
  std::vector<std::deque<Sent>> sent(static_cast<std::size_t>(nu));
  long checked = 0, mismatched = 0;
  double spread = 0.0;
  // What each vehicle broadcasts: (gamma, gamma') at the start of its period.
  const auto broadcast = [&](double t) {
    for (int k = 0; k < nu; ++k) {
      const auto& pf = dynamic_cast<const PathFollowingController&>(sim.agent(k).controller());
      Sent s;
      s.t = t;
      s.gamma = pf.state().gamma;
      s.gamma_dot = pf.state().gamma_dot;
      sent[static_cast<std::size_t>(k)].push_back(s);
    }
  };
  const auto check = [&](double t) {
    if (t < 0.5) return;
    for (int u = 0; u < nu; ++u) {
      const auto& pf = dynamic_cast<const PathFollowingController&>(sim.agent(u).controller());
      ASSERT_FALSE(pf.neighbour_nodes().empty());
      for (std::size_t q = 0; q < pf.neighbour_nodes().size(); ++q) {
        const int j = pf.neighbour_nodes()[q];
        const Sent* want = latest(sent[static_cast<std::size_t>(j)], radio, j, t);
        ASSERT_NE(want, nullptr);
        spread = std::max(spread,
                          std::abs(want->gamma - sent[static_cast<std::size_t>(j)].back().gamma));
        if ((pf.neighbour_gamma()[q] != want->gamma ||
             pf.neighbour_gamma_dot()[q] != want->gamma_dot) &&
            ++mismatched <= 3)
          ADD_FAILURE() << "t = " << t << ": uav" << u + 1 << " used gamma_" << j + 1 << " = "
                        << pf.neighbour_gamma()[q] << ", the radio delivered " << want->gamma
                        << " (sent at " << want->t << ")";
        ++checked;
      }
    }
  };
  fly(sim, broadcast, check);
  std::printf(
      "[measured] ch6_circle over a 50 ms radio: %ld neighbour views checked, %ld "
      "mismatches; gamma moves by up to %.3g in the latency\n",
      checked, mismatched, spread);
  EXPECT_EQ(mismatched, 0);
  EXPECT_GT(checked, 1000);
  EXPECT_GT(spread, 0.0);  // the delayed value differs from the current one: the test can fail
}

// Ch. 8: ch8_recovery. At every control update each multirotor's formation edge is its own
// broadcast estimate against the other's newest delivered broadcast, extrapolated over its age
// (p_j + (t - t_sent) v_j), and the edge rate its own velocity against the heard one.
TEST(DataPaths, NetCarriersFormOnTheOthersExtrapolatedBroadcast) {
  const auto sc = load("ch8_recovery", {"sim.duration=25"});
  RecoverySim sim(sc.recovery, sc.seed);
  const RadioSpec radio = radio_of(sc.recovery.network);
  std::vector<std::deque<Sent>> sent(2);
  long checked = 0;
  double worst = 0.0, min_age = 1e9;
  const auto check = [&](double t) {
    if (t < 1.0) return;
    for (int u = 0; u < 2; ++u) {
      const auto& nc = dynamic_cast<const NetRecoveryController&>(sim.agent(u).controller());
      if (nc.coordinator().released) continue;
      const int j = 1 - u;
      const int node_j = sim.agent(j).context().node;
      const Sent* want = latest(sent[static_cast<std::size_t>(j)], radio, node_j, t);
      ASSERT_NE(want, nullptr);
      const Vec3 p_j = want->p + (t - want->t) * want->v;
      const Sent& own = sent[static_cast<std::size_t>(u)].back();
      const Vec3 z = u == 0 ? Vec3(own.p - p_j) : Vec3(p_j - own.p);
      const Vec3 zd = u == 0 ? Vec3(own.v - want->v) : Vec3(want->v - own.v);
      worst = std::max({worst, (nc.edge() - z).norm(), (nc.edge_rate() - zd).norm()});
      min_age = std::min(min_age, t - want->t);
      ++checked;
    }
  };
  fly(
      sim, [&](double t) { states(sim, 2, t, sent); }, check);
  std::printf(
      "[measured] ch8_recovery: %ld edge views checked, largest difference %.3g m, "
      "message age at use >= %.3f s\n",
      checked, worst, min_age);
  EXPECT_GT(checked, 2000);
  EXPECT_LT(worst, 1e-12);
  EXPECT_GE(min_age, radio.latency - 1e-9);
}

// Ch. 8: ch8_recovery. At every coordinator tick with a fixed-wing fix, the coordinator acts on
// the fixed-wing's RTK fix extrapolated from its measurement time to now: within 0.3 m of the
// true position until the catch (2 cm RTK noise; the fix is 0.2-0.35 s old at about 9 m/s ground
// speed into the headwind, so a fix used as it was measured is 2-3 m behind).
TEST(DataPaths, CoordinatorPredictsTheFixedWingFromItsExtrapolatedFix) {
  const auto sc = load("ch8_recovery", {"sim.duration=25"});
  RecoverySim sim(sc.recovery, sc.seed);
  long checked = 0;
  double worst = 0.0, speed = 0.0, last = -1.0;
  fly(
      sim, [](double) {},
      [&](double t) {
        const auto& nc = dynamic_cast<const NetRecoveryController&>(sim.agent(0).controller());
        const CoordinatorInput& ci = nc.coordinator_input();
        // Until the catch (the fixed-wing in the net broadcasts no more).
        if (!ci.fw_valid || ci.t != t || ci.t == last || sim.state().caught) return;
        last = ci.t;
        worst = std::max(worst, (ci.fw_p - sim.state().fw.p).norm());
        speed = std::max(speed, ci.fw_v.norm());
        ++checked;
      });
  std::printf(
      "[measured] ch8_recovery: %ld coordinator ticks, fixed-wing predicted within %.3f m "
      "of the truth (speed up to %.1f m/s)\n",
      checked, worst, speed);
  EXPECT_GT(checked, 200);
  EXPECT_GT(speed, 5.0);
  EXPECT_LT(worst, 0.3);
}
