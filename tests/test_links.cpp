// Network model measured against its configuration: instant profile, exact latency, TDMA slot
// waits, Bernoulli loss within its binomial 99 % interval, outages, queue and inbox overflow,
// statistics consistency and determinism by seed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "slung/platform/links.hpp"

using namespace slung;

namespace {

Message make(int from, int to, double value, MessageType type = MessageType::kState) {
  Message m;
  m.type = type;
  m.from = from;
  m.to = to;
  m.count = 3;
  m.data[0] = value;
  m.data[1] = 2.0 * value;
  m.data[2] = -value;
  return m;
}

// Independent TDMA reference: smallest slot start of `node` >= t, by enumeration.
double reference_slot(int node, int nodes, double slot, double t) {
  const double frame = slot * nodes;
  for (long k = 0;; ++k) {
    const double s = static_cast<double>(k) * frame + node * slot;
    if (s >= t - 1e-9) return s;
  }
}

}  // namespace

TEST(LinksInstant, DeliversInTheSameTickWithPayload) {
  Network net;
  net.init(NetworkParams::instant(3), 1);
  Inbox in;
  in.init(8);
  for (int k = 0; k < 100; ++k) {
    const double t = 0.01 * k;
    EXPECT_EQ(net.send(make(0, 1, t, MessageType::kFormation), t), 1);
    EXPECT_EQ(net.send(make(2, kBroadcast, t, MessageType::kSupervisor), t), 2);
    in.clear();
    ASSERT_EQ(net.deliver(t, 1, in), 2);
    EXPECT_EQ(in[0].from, 0);
    EXPECT_EQ(in[0].type, MessageType::kFormation);
    EXPECT_EQ(in[0].t_sent, t);
    EXPECT_EQ(in[0].count, 3u);
    EXPECT_EQ(in[0].data[1], 2.0 * t);
    EXPECT_EQ(in[1].from, 2);
    EXPECT_EQ(in[1].to, 1);
    EXPECT_EQ(in[1].type, MessageType::kSupervisor);
    in.clear();
    ASSERT_EQ(net.deliver(t, 0, in), 1);  // the broadcast, not the unicast to 1
    EXPECT_EQ(in[0].from, 2);
    in.clear();
    ASSERT_EQ(net.deliver(t, 2, in), 0);  // a broadcast does not loop back
  }
  const LinkStats& s = net.stats(net.link_index(0, 1));
  EXPECT_EQ(s.sent, 100);
  EXPECT_EQ(s.delivered, 100);
  EXPECT_EQ(s.dropped(), 0);
  EXPECT_EQ(s.mean_latency(), 0.0);
}

TEST(LinksLatency, ExactDeliveryTime) {
  LinkParams l;
  l.latency = 0.05;
  Network net;
  net.init(NetworkParams::full_mesh(2, l, 0.0), 1);
  Inbox in;
  in.init(16);
  const double dt = 0.01;
  long got = 0;
  for (int k = 0; k < 1000; ++k) {
    const double t = dt * k;
    net.send(make(1, 0, t), t);
    in.clear();
    net.deliver(t, 0, in);
    for (std::size_t i = 0; i < in.size(); ++i) {
      EXPECT_NEAR(t - in[i].t_sent, 0.05, 1e-9);  // first delivery call at or after arrival
      EXPECT_NEAR(in[i].t_arrive - in[i].t_sent, 0.05, 1e-12);
      ++got;
    }
  }
  const LinkStats& s = net.stats(net.link_index(1, 0));
  EXPECT_EQ(got, 995);  // the last 5 are still in flight
  EXPECT_EQ(s.delivered, got);
  EXPECT_EQ(net.in_flight(net.link_index(1, 0)), 5u);
  EXPECT_NEAR(s.mean_latency(), 0.05, 1e-12);
}

// Four nodes, 10 ms slots (40 ms frame): every message from node 2 leaves at the start of one of
// node 2's slots, waits less than one frame, and the mean wait over uniformly spread send times
// is half a frame.
TEST(LinksTdma, SlotWaits) {
  const int nodes = 4;
  const double slot = 0.01, dt = 0.001, latency = 0.003;
  LinkParams l;
  l.latency = latency;
  Network net;
  net.init(NetworkParams::full_mesh(nodes, l, slot), 1);
  Inbox in;
  in.init(64);
  double wait_sum = 0.0;
  long n = 0;
  for (int k = 0; k < 4000; ++k) {
    const double t = dt * k;
    net.send(make(2, 0, t), t);
    const double expect_tx = reference_slot(2, nodes, slot, t);
    EXPECT_NEAR(net.next_slot(2, t), expect_tx, 1e-12) << t;
    in.clear();
    net.deliver(t, 0, in);
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double t_tx = in[i].t_arrive - latency;
      EXPECT_NEAR(t_tx, reference_slot(2, nodes, slot, in[i].t_sent), 1e-9);
      const double frames = (t_tx - 2 * slot) / (slot * nodes);
      EXPECT_NEAR(frames, std::round(frames), 1e-9);
      const double wait = t_tx - in[i].t_sent;
      EXPECT_GE(wait, -1e-12);
      EXPECT_LT(wait, slot * nodes);
      EXPECT_GE(t, in[i].t_arrive - 1e-9);
      EXPECT_LT(t, in[i].t_arrive + dt);
      wait_sum += wait;
      ++n;
    }
  }
  ASSERT_GT(n, 3900);
  // Sends on a 1 ms grid over 40 ms frames: waits 0, 1, ..., 39 ms, mean 19.5 ms.
  EXPECT_NEAR(wait_sum / static_cast<double>(n), 0.0195, 2e-4);
  const LinkStats& s = net.stats(net.link_index(2, 0));
  EXPECT_NEAR(s.mean_latency(), wait_sum / static_cast<double>(n) + latency, 1e-9);
  // Different nodes own different slots.
  EXPECT_NEAR(net.next_slot(0, 0.0101), 0.04, 1e-12);
  EXPECT_NEAR(net.next_slot(1, 0.0101), 0.05, 1e-12);
  EXPECT_NEAR(net.next_slot(3, 0.0101), 0.03, 1e-12);
  EXPECT_NEAR(net.next_slot(3, 0.03), 0.03, 1e-12);
}

// Bernoulli loss p = 0.2 over 10,000 messages per link: the dropped fraction lies in
// p +- 2.576 sqrt(p (1 - p) / n).
TEST(LinksLoss, FractionWithinBinomial99) {
  LinkParams l;
  l.latency = 0.0;
  l.loss = 0.2;
  Network net;
  net.init(NetworkParams::full_mesh(3, l, 0.0), 77);
  Inbox in;
  in.init(8);
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    net.send(make(0, kBroadcast, k), 0.01 * k);
    net.send(make(1, 2, k), 0.01 * k);
    for (int node = 0; node < 3; ++node) {
      in.clear();
      net.deliver(0.01 * k, node, in);
    }
  }
  const double half = 2.576 * std::sqrt(0.2 * 0.8 / n);
  for (const auto& [from, to] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
    const LinkStats& s = net.stats(net.link_index(from, to));
    EXPECT_EQ(s.sent, n);
    EXPECT_EQ(s.dropped_loss + s.delivered, n);
    const double frac = static_cast<double>(s.dropped_loss) / n;
    EXPECT_NEAR(frac, 0.2, half) << from << "->" << to;
    RecordProperty("loss_fraction_" + std::to_string(from) + std::to_string(to),
                   std::to_string(frac));
  }
}

TEST(LinksOutage, DropsEverythingInTheWindow) {
  LinkParams l;
  l.latency = 0.02;
  l.outages = {{1.0, 2.0}};
  NetworkParams p = NetworkParams::full_mesh(2, l, 0.0);
  p.links[1].outages.clear();  // 1 -> 0 stays up
  Network net;
  net.init(p, 3);
  Inbox in;
  in.init(16);
  std::vector<double> got;
  for (int k = 0; k < 300; ++k) {
    const double t = 0.01 * k;
    net.send(make(0, 1, t), t);
    net.send(make(1, 0, t), t);
    in.clear();
    net.deliver(t, 1, in);
    for (std::size_t i = 0; i < in.size(); ++i) got.push_back(in[i].t_sent);
    in.clear();
    net.deliver(t, 0, in);
  }
  const LinkStats& s = net.stats(net.link_index(0, 1));
  EXPECT_EQ(s.dropped_outage, 100);
  for (const double t : got) EXPECT_TRUE(t < 1.0 - 1e-9 || t >= 2.0 - 1e-9) << t;
  EXPECT_EQ(static_cast<long>(got.size()), 300 - 100 - 2);  // 2 still in flight
  EXPECT_EQ(net.stats(net.link_index(1, 0)).dropped(), 0);
}

// Random loss, an outage and a queue of 4 on a 100 ms link sent every 10 ms (overflow), plus a
// 2-message inbox: sent = delivered + dropped + in flight at every tick, latency sum consistent.
TEST(LinksStats, CountersConsistent) {
  LinkParams l;
  l.latency = 0.1;
  l.loss = 0.1;
  l.outages = {{0.5, 0.8}};
  NetworkParams p = NetworkParams::full_mesh(3, l, 0.0);
  p.queue_capacity = 4;
  Network net;
  net.init(p, 5);
  Inbox in;
  in.init(2);
  for (int k = 0; k < 500; ++k) {
    const double t = 0.01 * k;
    net.send(make(0, kBroadcast, t), t);
    net.send(make(1, 0, t), t);
    if (k % 10 == 0) {
      for (int node = 0; node < 3; ++node) {
        in.clear();
        net.deliver(t, node, in);
        EXPECT_LE(in.size(), 2u);
      }
    }
    for (int li = 0; li < static_cast<int>(p.links.size()); ++li) {
      const LinkStats& s = net.stats(li);
      ASSERT_EQ(s.sent, s.delivered + s.dropped() + static_cast<long>(net.in_flight(li)));
    }
  }
  const LinkStats& s = net.stats(net.link_index(0, 1));
  EXPECT_EQ(s.sent, 500);
  EXPECT_GT(s.dropped_overflow, 0);
  EXPECT_GT(s.dropped_loss, 0);
  EXPECT_GT(s.dropped_outage, 0);
  EXPECT_GE(s.mean_latency(), 0.1 - 1e-12);
  EXPECT_NEAR(s.latency_sum, s.mean_latency() * static_cast<double>(s.delivered), 1e-9);
  EXPECT_EQ(net.stats(net.link_index(1, 2)).sent, 0);
}

TEST(LinksRouting, UnroutableAndValidation) {
  NetworkParams p;
  p.nodes = 3;
  p.links = {{0, 1, 0.01, 0.0, {}}};
  Network net;
  net.init(p, 1);
  EXPECT_EQ(net.send(make(1, 0, 0.0), 0.0), 0);
  EXPECT_EQ(net.send(make(7, 0, 0.0), 0.0), 0);
  EXPECT_EQ(net.unroutable(), 2);
  EXPECT_EQ(net.send(make(0, kBroadcast, 0.0), 0.0), 1);
  EXPECT_EQ(net.link_index(1, 0), -1);
  EXPECT_EQ(validate(p), "");
  NetworkParams bad = p;
  bad.links.push_back({0, 1, 0.01, 0.0, {}});
  EXPECT_NE(validate(bad), "");
  bad = p;
  bad.links[0].loss = 1.5;
  EXPECT_NE(validate(bad), "");
  bad = p;
  bad.links[0].to = 3;
  EXPECT_NE(validate(bad), "");
  bad = p;
  bad.links[0].to = 0;
  EXPECT_NE(validate(bad), "");
  EXPECT_THROW(net.init(bad, 1), std::invalid_argument);
}

TEST(LinksDeterminism, SameSeedIdenticalDifferentSeedDiffers) {
  LinkParams l;
  l.latency = 0.0;
  l.loss = 0.3;
  auto pattern = [&](std::uint64_t seed) {
    Network net;
    net.init(NetworkParams::full_mesh(3, l, 0.0), seed);
    Inbox in;
    in.init(8);
    std::vector<int> got;
    for (int k = 0; k < 2000; ++k) {
      net.send(make(0, kBroadcast, k), 0.01 * k);
      for (int node : {1, 2}) {
        in.clear();
        got.push_back(net.deliver(0.01 * k, node, in));
      }
    }
    return got;
  };
  const auto a = pattern(9), b = pattern(9), c = pattern(10);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // The two links out of node 0 draw independently: their patterns differ.
  int differ = 0;
  for (std::size_t i = 0; i + 1 < a.size(); i += 2) differ += a[i] != a[i + 1];
  EXPECT_GT(differ, 500);
}
