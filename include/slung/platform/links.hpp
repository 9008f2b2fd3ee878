// Communication network between the vehicles and the ground (thesis Section 2.7 and 8.4.6:
// Ubiquiti radios with the AIRMAX TDMA protocol, "constant throughput with minimal latency
// variance"). Nodes 0..N-1 (vehicles and ground stations, numbered by the caller) exchange
// typed fixed-size messages over directed links.
//
// Per link: a constant latency (s), Bernoulli loss with probability `loss` (one seeded
// std::mt19937_64 per link), scheduled outages [start, end) during which everything on the
// link is lost, and a fixed-capacity queue of messages in flight (overflow = drop).
// TDMA: with slot > 0 the frame is slot x N and node i may transmit only in its own slot
// [k frame + i slot, k frame + (i + 1) slot); a message sent at t waits for the sender's next
// slot start t_tx >= t (t_tx = t when t is a slot start) and arrives at t_arrive = t_tx +
// latency. An outage or loss is decided at t_tx. Whole messages fit in a slot (no bandwidth
// model). Times in s; nothing allocates after init().
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "slung/platform/ring_buffer.hpp"

namespace slung {

enum class MessageType : std::uint8_t {
  kState,       // a vehicle's position / velocity / load state
  kFormation,   // formation or coordination variables (Ch. 5, Ch. 7)
  kPath,        // path / reference from the ground or a leader (Ch. 8)
  kSupervisor,  // mode changes, abort (Section 8.4.6)
  kCommand,     // operator commands
  kHeartbeat,
};

inline constexpr int kBroadcast = -1;
inline constexpr std::size_t kPayloadMax = 24;

struct Message {
  MessageType type = MessageType::kState;
  int from = 0;
  int to = kBroadcast;      // a node, or kBroadcast (every link out of `from`)
  double t_sent = 0.0;      // set by Network::send (s)
  double t_arrive = 0.0;    // set by Network::send: t_tx + latency (s)
  std::uint32_t count = 0;  // number of used entries in data
  std::array<double, kPayloadMax> data{};
};

struct LinkOutage {
  double start = 0.0, end = 0.0;  // [start, end) (s)
};

struct LinkParams {
  int from = 0, to = 0;
  double latency = 0.02;  // s
  double loss = 0.0;      // probability that a message is lost
  std::vector<LinkOutage> outages;
};

struct NetworkParams {
  int nodes = 1;
  double slot = 0.0;                // TDMA slot period (s); 0 = no TDMA (transmit at once)
  std::size_t queue_capacity = 64;  // messages in flight per link
  std::vector<LinkParams> links;
  // Every ordered pair of distinct nodes, each link a copy of `proto` (from/to overwritten).
  static NetworkParams full_mesh(int nodes, const LinkParams& proto, double slot);
  // Full mesh with zero latency, no TDMA and no loss: delivered in the same tick.
  static NetworkParams instant(int nodes);
};

// Empty when the configuration is valid, otherwise the first problem found.
std::string validate(const NetworkParams& p);

struct LinkStats {
  long sent = 0;  // messages put on the link (a broadcast counts once per link)
  long delivered = 0;
  long dropped_loss = 0;      // Bernoulli loss
  long dropped_outage = 0;    // scheduled outage
  long dropped_overflow = 0;  // link queue or receiver inbox full
  double latency_sum = 0.0;   // sum of t_arrive - t_sent over delivered messages (s)
  long dropped() const { return dropped_loss + dropped_outage + dropped_overflow; }
  double mean_latency() const {
    return delivered > 0 ? latency_sum / static_cast<double>(delivered) : 0.0;
  }
};

// A receiver's fixed-capacity message list, filled by Network::deliver.
class Inbox {
 public:
  void init(std::size_t capacity) {
    buf_.assign(capacity, Message{});
    size_ = 0;
  }
  void clear() { size_ = 0; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return buf_.size(); }
  bool full() const { return size_ == buf_.size(); }
  bool push(const Message& m) {
    if (full()) return false;
    buf_[size_++] = m;
    return true;
  }
  const Message& operator[](std::size_t i) const { return buf_[i]; }

 private:
  std::vector<Message> buf_;
  std::size_t size_ = 0;
};

class Network {
 public:
  // Throws std::invalid_argument with validate()'s message. Link i gets its own generator,
  // seeded with splitmix64(seed + i + 1), so links are independent and reproducible.
  void init(const NetworkParams& p, std::uint64_t seed);

  // Sends msg (from msg.from to msg.to, or on every link out of msg.from for kBroadcast) at
  // time t. Returns the number of links it was queued on; lost, outage and overflow drops are
  // counted per link, a destination with no link in unroutable().
  int send(const Message& msg, double t);

  // Appends to `inbox` (without clearing it) every message for `node` with t_arrive <= t, sender
  // by sender in node order, FIFO within a link; returns how many were appended. A full inbox
  // drops the message (counted as overflow on its link).
  int deliver(double t, int node, Inbox& inbox);

  // Next transmission time >= t of `node` (t itself without TDMA).
  double next_slot(int node, double t) const;
  // Index of the link from -> to in params().links, -1 when there is none.
  int link_index(int from, int to) const;
  const LinkStats& stats(int link) const { return links_[static_cast<std::size_t>(link)].stats; }
  // Messages still in flight on a link.
  std::size_t in_flight(int link) const {
    return links_[static_cast<std::size_t>(link)].queue.size();
  }
  long unroutable() const { return unroutable_; }
  const NetworkParams& params() const { return p_; }

 private:
  struct Link {
    RingBuffer<Message> queue;
    std::mt19937_64 rng;
    LinkStats stats;
  };
  bool queue_on(int link, const Message& msg, double t);
  NetworkParams p_;
  std::vector<Link> links_;
  std::vector<int> index_;  // nodes x nodes -> link, -1 if none
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
  long unroutable_ = 0;
};

}  // namespace slung
