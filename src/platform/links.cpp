// Communication network with TDMA, latency, loss and outages; see slung/platform/links.hpp.
#include "slung/platform/links.hpp"

#include <cmath>
#include <stdexcept>

namespace slung {

namespace {

constexpr double kTimeEps = 1e-9;  // s, for comparisons of times on the tick grid

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

bool in_outage(const LinkParams& l, double t) {
  for (const auto& o : l.outages)
    if (t >= o.start - kTimeEps && t < o.end - kTimeEps) return true;
  return false;
}

}  // namespace

NetworkParams NetworkParams::full_mesh(int nodes, const LinkParams& proto, double slot) {
  NetworkParams p;
  p.nodes = nodes;
  p.slot = slot;
  for (int i = 0; i < nodes; ++i)
    for (int j = 0; j < nodes; ++j) {
      if (i == j) continue;
      LinkParams l = proto;
      l.from = i;
      l.to = j;
      p.links.push_back(l);
    }
  return p;
}

NetworkParams NetworkParams::instant(int nodes) {
  LinkParams l;
  l.latency = 0.0;
  l.loss = 0.0;
  return full_mesh(nodes, l, 0.0);
}

std::string validate(const NetworkParams& p) {
  if (p.nodes < 1) return "network: nodes must be >= 1";
  if (p.slot < 0.0) return "network: slot must be >= 0";
  if (p.queue_capacity < 1) return "network: queue_capacity must be >= 1";
  std::vector<char> seen(static_cast<std::size_t>(p.nodes * p.nodes), 0);
  for (std::size_t i = 0; i < p.links.size(); ++i) {
    const LinkParams& l = p.links[i];
    const std::string w = "network: link " + std::to_string(i) + ": ";
    if (l.from < 0 || l.from >= p.nodes || l.to < 0 || l.to >= p.nodes)
      return w + "node out of range";
    if (l.from == l.to) return w + "from == to";
    char& s = seen[static_cast<std::size_t>(l.from * p.nodes + l.to)];
    if (s) return w + "duplicate link";
    s = 1;
    if (l.latency < 0.0) return w + "latency must be >= 0";
    if (!(l.loss >= 0.0 && l.loss <= 1.0)) return w + "loss must be in [0, 1]";
    for (const auto& o : l.outages)
      if (!(o.end >= o.start)) return w + "an outage ends before it starts";
  }
  return {};
}

void Network::init(const NetworkParams& p, std::uint64_t seed) {
  const std::string e = validate(p);
  if (!e.empty()) throw std::invalid_argument(e);
  p_ = p;
  links_.clear();
  links_.resize(p.links.size());
  index_.assign(static_cast<std::size_t>(p.nodes * p.nodes), -1);
  for (std::size_t i = 0; i < p.links.size(); ++i) {
    links_[i].queue.init(p.queue_capacity);
    links_[i].rng.seed(splitmix64(seed + i + 1));
    links_[i].stats = LinkStats{};
    index_[static_cast<std::size_t>(p.links[i].from * p.nodes + p.links[i].to)] =
        static_cast<int>(i);
  }
  u01_.reset();
  unroutable_ = 0;
}

int Network::link_index(int from, int to) const {
  if (from < 0 || to < 0 || from >= p_.nodes || to >= p_.nodes) return -1;
  return index_[static_cast<std::size_t>(from * p_.nodes + to)];
}

double Network::next_slot(int node, double t) const {
  if (p_.slot <= 0.0) return t;
  // TDMA: node i owns [k F + i s, k F + (i + 1) s) with frame F = s N; next start >= t.
  const double frame = p_.slot * p_.nodes;
  const double offset = p_.slot * node;
  const double k = std::ceil((t - offset) / frame - kTimeEps);
  return offset + k * frame;
}

bool Network::queue_on(int li, const Message& msg, double t) {
  Link& l = links_[static_cast<std::size_t>(li)];
  const LinkParams& lp = p_.links[static_cast<std::size_t>(li)];
  ++l.stats.sent;
  // One draw per message and link whatever happens, so the loss stream does not depend on
  // outages or overflow.
  const double u = u01_(l.rng);
  Message m = msg;
  m.t_sent = t;
  const double t_tx = next_slot(msg.from, t);
  m.t_arrive = t_tx + lp.latency;
  if (in_outage(lp, t_tx)) {
    ++l.stats.dropped_outage;
    return false;
  }
  if (u < lp.loss) {
    ++l.stats.dropped_loss;
    return false;
  }
  if (!l.queue.push(m)) {
    ++l.stats.dropped_overflow;
    return false;
  }
  return true;
}

int Network::send(const Message& msg, double t) {
  if (msg.from < 0 || msg.from >= p_.nodes) {
    ++unroutable_;
    return 0;
  }
  int queued = 0;
  if (msg.to == kBroadcast) {
    for (int j = 0; j < p_.nodes; ++j) {
      const int li = link_index(msg.from, j);
      if (li >= 0) {
        Message m = msg;
        m.to = j;
        queued += queue_on(li, m, t) ? 1 : 0;
      }
    }
    return queued;
  }
  const int li = link_index(msg.from, msg.to);
  if (li < 0) {
    ++unroutable_;
    return 0;
  }
  return queue_on(li, msg, t) ? 1 : 0;
}

int Network::deliver(double t, int node, Inbox& inbox) {
  int n = 0;
  if (node < 0 || node >= p_.nodes) return 0;
  for (int i = 0; i < p_.nodes; ++i) {
    const int li = link_index(i, node);
    if (li < 0) continue;
    Link& l = links_[static_cast<std::size_t>(li)];
    while (!l.queue.empty() && l.queue.front().t_arrive <= t + kTimeEps) {
      const Message& m = l.queue.front();
      if (inbox.push(m)) {
        ++l.stats.delivered;
        l.stats.latency_sum += m.t_arrive - m.t_sent;
        ++n;
      } else {
        ++l.stats.dropped_overflow;
      }
      l.queue.pop();
    }
  }
  return n;
}

}  // namespace slung
