#include "envs.hpp"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "slung/control/controllers.hpp"
#include "slung/io/session.hpp"
#include "slung/scenario/scenario.hpp"

namespace pyb = pybind11;
using namespace pybind11::literals;

namespace slung::py {

namespace {

using scenario::Scenario;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// The scenario of one episode: the seed, and with wind_range > 0 the mean wind's x and y moved
// by U(-wind_range, wind_range) drawn from the seed.
template <class WindOf>
std::shared_ptr<const Scenario> episode_scenario(const Scenario& base, std::uint64_t seed,
                                                 double wind_range, WindOf wind_of) {
  auto sc = std::make_shared<Scenario>(base);
  sc->seed = seed;
  if (wind_range > 0) {
    std::mt19937_64 rng(splitmix64(seed));
    std::uniform_real_distribution<double> u(-wind_range, wind_range);
    WindParams& w = wind_of(*sc);
    w.mean.x() += u(rng);
    w.mean.y() += u(rng);
  }
  return sc;
}

// The environment's action as a vehicle's controller: the setpoint set before each control
// period. It keeps the latest state message heard from every other vehicle (its radio inbox), and
// may run the scenario's own controller beside it for its reference (its output is unused).
class ActionController final : public Controller {
 public:
  struct Heard {
    Vec3 p = Vec3::Zero(), v = Vec3::Zero();
    double t_sent = 0.0;
    bool heard = false;
  };
  ActionController(const VehicleContext& ctx, std::unique_ptr<Controller> reference)
      : Controller(ctx),
        ref_(std::move(reference)),
        heard_(static_cast<std::size_t>(ctx.vehicles)) {
    sp_ = Controller::initial_setpoint();
  }
  void observe(const VehicleMeasurement& m) override {
    if (ref_) ref_->observe(m);
  }
  void receive(const Message& msg) override {
    if (msg.type != MessageType::kState || msg.from < 0 ||
        msg.from >= static_cast<int>(heard_.size()) || msg.from == context().node)
      return;
    Heard& h = heard_[static_cast<std::size_t>(msg.from)];
    h.p = get3(msg, 0);
    h.v = get3(msg, 3);
    h.t_sent = msg.t_sent;
    h.heard = true;
  }
  void update(const ControlInput& in, ControlOutput& out) override {
    if (ref_) {
      scratch_.clear_messages();
      ref_->update(in, scratch_);
    }
    out.setpoint = sp_;
  }
  Setpoint initial_setpoint() const override { return sp_; }

  void set(const Vec3& force) {
    sp_ = Setpoint{};
    sp_.force = force;
  }
  const Heard& heard(int k) const { return heard_[static_cast<std::size_t>(k)]; }
  double g() const { return context().g; }
  // The reference of the scenario's Ch. 3 controller (reference-model output), if it has one.
  bool reference(Vec3& p, Vec3& v) const {
    const auto* bs = dynamic_cast<const BacksteppingController*>(ref_.get());
    if (!bs) return false;
    p = bs->state().xi_raw.head<3>();
    v = bs->state().xi_raw.segment<3>(3);
    return true;
  }

 private:
  std::unique_ptr<Controller> ref_;
  std::vector<Heard> heard_;
  Setpoint sp_;
  ControlOutput scratch_;
};

// ---------------------------------------------------------------------------------------------

// What both kinds of episode share.
struct EpisodeOptions {
  bool acceleration = false;  // action = desired acceleration {n} (m/s^2) instead of force (N)
  double ground_z = 0.0;      // NED z of the ground (m): terminated when below it
  double wind_range = 0.0;    // m/s: each reset adds U(-r, r) to the mean wind's x and y
  long max_steps = 0;         // env steps per episode (0: the scenario's duration)
  double termination_penalty = 0.0;
};

struct SingleLiftOptions : EpisodeOptions {
  double w_p = 1.0, w_v = 0.1, w_swing = 10.0, w_rate = 1.0, w_u = 0.01;
  double max_position_error = 10.0;  // m from the reference
  double max_swing = 1.0;            // rad, |phi_L| or |theta_L|
};

class SingleLiftCore {
 public:
  static constexpr int kObs = 16;
  SingleLiftCore(std::shared_ptr<const Scenario> s, const SingleLiftOptions& o)
      : base_(std::move(s)), o_(o) {
    if (base_->family != "single_lift")
      throw std::invalid_argument("SlungSingleLift-v0 needs a single-lift scenario (got " +
                                  base_->name + ", a " + base_->family + " scenario)");
    m_tot_ = base_->single_lift.plant.m_c + base_->single_lift.plant.m_L;
    g_ = base_->single_lift.plant.g;
  }

  void reset(std::uint64_t seed, float* obs) {
    scenario_ = episode_scenario(*base_, seed, o_.wind_range,
                                 [](Scenario& x) -> WindParams& { return x.single_lift.wind; });
    io::SessionOptions opt;
    opt.record_log = false;
    ActionController** slot = &act_;
    const ControllerSpec* spec = scenario_->single_lift.controller.get();
    opt.controllers = {[slot, spec](const VehicleContext& ctx) {
      auto c = std::make_unique<ActionController>(ctx, spec ? spec->make(ctx) : nullptr);
      *slot = c.get();
      return std::unique_ptr<Controller>(std::move(c));
    }};
    run_ = std::make_unique<io::RunSession>(*scenario_, std::move(opt));
    run_->begin_tick();
    p0_ = run_->truth(0).p;
    steps_ = 0;
    reason_.clear();
    observe(obs);
  }

  // One control period with the action; returns the reward.
  double step(const double* a, float* obs, bool& terminated, bool& truncated) {
    const Vec3 u(a[0], a[1], a[2]);
    const Vec3 F = o_.acceleration ? Vec3(m_tot_ * (u - g_ * Vec3::UnitZ())) : u;
    act_->set(F);
    run_->step_control(true);
    ++steps_;
    observe(obs);
    terminated = truncated = false;
    reason_.clear();
    if (run_->failed()) {
      terminated = true;
      reason_ = run_->error();
      return -o_.termination_penalty;
    }
    const PlatformTruth x = run_->truth(0);
    Vec3 p_ref = p0_, v_ref = Vec3::Zero();
    act_->reference(p_ref, v_ref);
    const Vec3 e_p = x.p - p_ref, e_v = x.v - v_ref;
    const Vec3 du = (F + m_tot_ * g_ * Vec3::UnitZ()) / (m_tot_ * g_);
    const double dtc = run_->dt() * static_cast<double>(run_->control_every());
    double r = -dtc * (o_.w_p * e_p.squaredNorm() + o_.w_v * e_v.squaredNorm() +
                       o_.w_swing * x.load_angles.squaredNorm() +
                       o_.w_rate * x.load_rates.squaredNorm() + o_.w_u * du.squaredNorm());
    if (e_p.norm() > o_.max_position_error)
      reason_ = "position error above max_position_error";
    else if (x.load_angles.cwiseAbs().maxCoeff() > o_.max_swing)
      reason_ = "load angle above max_swing";
    else if (x.p.z() > o_.ground_z)
      reason_ = "the vehicle went below the ground";
    if (!reason_.empty()) {
      terminated = true;
      r -= o_.termination_penalty;
    } else if (run_->at_end() || (o_.max_steps > 0 && steps_ >= o_.max_steps)) {
      truncated = true;
    }
    return r;
  }

  const std::string& reason() const { return reason_; }
  double t() const { return run_ ? run_->t() : 0.0; }
  long steps() const { return steps_; }
  io::RunSession& run() { return *run_; }
  double total_mass() const { return m_tot_; }
  double g() const { return g_; }

 private:
  void observe(float* obs) const {
    const VehicleMeasurement& me = run_->measurement(0);
    Vec3 p_ref = p0_, v_ref = Vec3::Zero();
    act_->reference(p_ref, v_ref);
    int i = 0;
    const auto put = [&](double v) { obs[i++] = static_cast<float>(v); };
    for (int c = 0; c < 3; ++c) put(me.p(c));
    for (int c = 0; c < 3; ++c) put(me.v(c));
    put(me.load_angles.x());
    put(me.load_angles.y());
    put(me.load_rates.x());
    put(me.load_rates.y());
    for (int c = 0; c < 3; ++c) put(p_ref(c));
    for (int c = 0; c < 3; ++c) put(v_ref(c));
  }

  std::shared_ptr<const Scenario> base_, scenario_;
  SingleLiftOptions o_;
  std::unique_ptr<io::RunSession> run_;
  ActionController* act_ = nullptr;
  Vec3 p0_ = Vec3::Zero();
  double m_tot_ = 1.0, g_ = 9.81;
  long steps_ = 0;
  std::string reason_;
};

// ---------------------------------------------------------------------------------------------

struct CoopOptions : EpisodeOptions {
  Vec3 target_offset = Vec3(5, 0, 0);  // m: the load's goal relative to its start, {n}
  double w_p = 1.0, w_swing = 1.0, w_u = 0.01;
  double max_load_error = 15.0;  // m
  double min_separation = 0.3;   // m between two vehicles
};

class CoopCore {
 public:
  CoopCore(std::shared_ptr<const Scenario> s, const CoopOptions& o) : base_(std::move(s)), o_(o) {
    if (base_->family != "multibody" || base_->multibody.load < 0)
      throw std::invalid_argument("SlungCoopTransport-v0 needs a multibody scenario with a load");
    n_ = static_cast<int>(base_->multibody.uavs.size());
    const MultibodySimModel& m = base_->multibody;
    const double m_load = m.mb.bodies[static_cast<std::size_t>(m.load)].mass;
    for (const auto& u : m.uavs) share_.push_back(u.params.mass + m_load / n_);
  }
  int n() const { return n_; }
  int obs_dim() const { return 12 + 8 * (n_ - 1); }

  void reset(std::uint64_t seed, float* obs) {
    scenario_ = episode_scenario(*base_, seed, o_.wind_range,
                                 [](Scenario& x) -> WindParams& { return x.multibody.wind; });
    io::SessionOptions opt;
    opt.record_log = false;
    act_.assign(static_cast<std::size_t>(n_), nullptr);
    for (int k = 0; k < n_; ++k) {
      ActionController** slot = &act_[static_cast<std::size_t>(k)];
      opt.controllers.push_back([slot](const VehicleContext& ctx) {
        auto c = std::make_unique<ActionController>(ctx, nullptr);
        *slot = c.get();
        return std::unique_ptr<Controller>(std::move(c));
      });
    }
    run_ = std::make_unique<io::RunSession>(*scenario_, std::move(opt));
    run_->begin_tick();
    target_ = run_->load_position() + o_.target_offset;
    steps_ = 0;
    reason_.clear();
    observe(obs);
  }

  void step(const double* a, float* obs, double* reward, bool& terminated, bool& truncated) {
    for (int k = 0; k < n_; ++k) {
      const Vec3 u(a[3 * k], a[3 * k + 1], a[3 * k + 2]);
      const double g = act_[static_cast<std::size_t>(k)]->g();
      act_[static_cast<std::size_t>(k)]->set(
          o_.acceleration ? Vec3(share_[static_cast<std::size_t>(k)] * (u - g * Vec3::UnitZ()))
                          : u);
    }
    run_->step_control(true);
    ++steps_;
    observe(obs);
    terminated = truncated = false;
    reason_.clear();
    if (run_->failed()) {
      terminated = true;
      reason_ = run_->error();
      for (int k = 0; k < n_; ++k) reward[k] = -o_.termination_penalty;
      return;
    }
    // One team reward: the load's distance from its goal, its swing (horizontal offset from the
    // vehicles' centroid) and the control effort.
    const Vec3 pl = run_->load_position();
    Vec3 centroid = Vec3::Zero();
    std::vector<Vec3>& p = p_;
    p.resize(static_cast<std::size_t>(n_));
    for (int k = 0; k < n_; ++k) {
      p[static_cast<std::size_t>(k)] = run_->truth(k).p;
      centroid += p[static_cast<std::size_t>(k)] / n_;
    }
    double effort = 0.0;
    for (int k = 0; k < n_; ++k) {
      const double w = share_[static_cast<std::size_t>(k)] * act_[static_cast<std::size_t>(k)]->g();
      const Vec3 F(a[3 * k], a[3 * k + 1], a[3 * k + 2]);
      const Vec3 du = o_.acceleration ? Vec3(F / act_[static_cast<std::size_t>(k)]->g())
                                      : Vec3((F + w * Vec3::UnitZ()) / w);
      effort += du.squaredNorm();
    }
    const Vec3 swing = pl - centroid;
    const double dtc = run_->dt() * static_cast<double>(run_->control_every());
    double r = -dtc * (o_.w_p * (pl - target_).squaredNorm() +
                       o_.w_swing * swing.head<2>().squaredNorm() + o_.w_u * effort / n_);
    double min_sep = 1e9;
    bool below = false;
    for (int i = 0; i < n_; ++i) {
      below = below || p[static_cast<std::size_t>(i)].z() > o_.ground_z;
      for (int j = i + 1; j < n_; ++j)
        min_sep = std::min(
            min_sep, (p[static_cast<std::size_t>(i)] - p[static_cast<std::size_t>(j)]).norm());
    }
    if ((pl - target_).norm() > o_.max_load_error)
      reason_ = "load error above max_load_error";
    else if (min_sep < o_.min_separation)
      reason_ = "two vehicles closer than min_separation";
    else if (below || pl.z() > o_.ground_z)
      reason_ = "a vehicle or the load went below the ground";
    if (!reason_.empty()) {
      terminated = true;
      r -= o_.termination_penalty;
    } else if (run_->at_end() || (o_.max_steps > 0 && steps_ >= o_.max_steps)) {
      truncated = true;
    }
    for (int k = 0; k < n_; ++k) reward[k] = r;
  }

  const std::string& reason() const { return reason_; }
  double t() const { return run_ ? run_->t() : 0.0; }
  Vec3 target() const { return target_; }
  double share(int k) const { return share_.at(static_cast<std::size_t>(k)); }

 private:
  void observe(float* obs) const {
    const int d = obs_dim();
    for (int k = 0; k < n_; ++k) {
      float* o = obs + static_cast<std::ptrdiff_t>(k) * d;
      const VehicleMeasurement& me = run_->measurement(k);
      int i = 0;
      const auto put = [&](double v) { o[i++] = static_cast<float>(v); };
      const auto put3v = [&](const Vec3& v) {
        for (int c = 0; c < 3; ++c) put(v(c));
      };
      put3v(me.p);
      put3v(me.v);
      put3v(me.cable_force * me.tension_scale);
      put3v(target_ - me.p);
      const ActionController& a = *act_[static_cast<std::size_t>(k)];
      for (int j = 0; j < n_; ++j) {
        if (j == k) continue;
        const ActionController::Heard& h = a.heard(j);
        put3v(h.heard ? Vec3(h.p - me.p) : Vec3::Zero());
        put3v(h.heard ? h.v : Vec3::Zero());
        put(h.heard ? run_->t() - h.t_sent : 0.0);
        put(h.heard ? 1.0 : 0.0);
      }
    }
  }

  std::shared_ptr<const Scenario> base_, scenario_;
  CoopOptions o_;
  int n_ = 0;
  std::vector<double> share_;
  std::unique_ptr<io::RunSession> run_;
  std::vector<ActionController*> act_;
  std::vector<Vec3> p_;
  Vec3 target_ = Vec3::Zero();
  long steps_ = 0;
  std::string reason_;
};

// ---------------------------------------------------------------------------------------------

// T-1 worker threads plus the caller; run(f) calls f(w) for every w in [0, T) and waits. A
// thread that waits spins for a while before it sleeps: an env step is a few hundred
// microseconds, less than waking a sleeping thread costs on a busy machine.
class Pool {
 public:
  explicit Pool(int threads) : n_(std::max(1, threads)) {
    for (int w = 1; w < n_; ++w) th_.emplace_back([this, w] { loop(w); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mu_);
      stop_.store(true);
    }
    cv_.notify_all();
    for (std::thread& t : th_) t.join();
  }
  int size() const { return n_; }
  void run(const std::function<void(int)>& f) {
    job_ = &f;
    pending_.store(n_ - 1, std::memory_order_release);
    {
      std::lock_guard<std::mutex> lock(mu_);
      gen_.fetch_add(1, std::memory_order_acq_rel);
    }
    cv_.notify_all();
    f(0);
    for (long spin = 0; pending_.load(std::memory_order_acquire) != 0;) {
      if (++spin < kSpin) continue;
      std::unique_lock<std::mutex> lock(mu_);
      done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
    }
    job_ = nullptr;
  }

 private:
  static constexpr long kSpin = 200000;
  void loop(int w) {
    long seen = 0;
    while (true) {
      for (long spin = 0; gen_.load(std::memory_order_acquire) == seen && !stop_.load();) {
        if (++spin < kSpin) continue;
        std::unique_lock<std::mutex> lock(mu_);
        cv_.wait(lock, [&] { return stop_.load() || gen_.load() != seen; });
      }
      if (stop_.load()) return;
      seen = gen_.load(std::memory_order_acquire);
      (*job_)(w);
      if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(mu_);
        done_.notify_one();
      }
    }
  }
  int n_;
  std::vector<std::thread> th_;
  std::mutex mu_;
  std::condition_variable cv_, done_;
  const std::function<void(int)>* job_ = nullptr;
  std::atomic<long> gen_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
};

// K single-lift worlds stepped on T threads (thread w steps the contiguous block
// [w K / T, (w + 1) K / T); every world is independent, so results do not depend on T). Autoreset
// as Gymnasium's vector envs (next step): the step after an episode ended resets that world (its
// action unused) and returns its first observation, reward 0, not done.
class VectorCore {
 public:
  VectorCore(std::shared_ptr<const Scenario> s, const SingleLiftOptions& o, int k, int threads)
      : pool_(std::min(std::max(1, threads), std::max(1, k))) {
    if (k < 1) throw std::invalid_argument("num_envs must be >= 1");
    for (int i = 0; i < k; ++i) envs_.push_back(std::make_unique<SingleLiftCore>(s, o));
    seed_.assign(static_cast<std::size_t>(k), 0);
    episode_.assign(static_cast<std::size_t>(k), 0);
    ended_.assign(static_cast<std::size_t>(k), 0);
    reason_.assign(static_cast<std::size_t>(k), std::string());
  }
  int size() const { return static_cast<int>(envs_.size()); }
  int threads() const { return pool_.size(); }

  void reset(const std::vector<std::uint64_t>& seeds, float* obs) {
    const int K = size();
    std::vector<std::string> errors(static_cast<std::size_t>(K));
    pool_.run([&](int w) {
      for (int i = begin(w), e = begin(w + 1); i < e; ++i) {
        const auto u = static_cast<std::size_t>(i);
        try {
          seed_[u] = seeds[u];
          episode_[u] = 0;
          ended_[u] = 0;
          envs_[u]->reset(seeds[u], obs + static_cast<std::ptrdiff_t>(i) * SingleLiftCore::kObs);
        } catch (const std::exception& ex) {
          errors[u] = ex.what();
        }
      }
    });
    for (const std::string& e : errors)
      if (!e.empty()) throw std::runtime_error(e);
  }

  // The action bounds (clipped to) and the actions' check: finite (std::invalid_argument).
  void set_bounds(const Vec3& lo, const Vec3& hi) {
    lo_ = lo;
    hi_ = hi;
  }
  void step(const double* raw, float* obs, double* rew, bool* term, bool* trunc) {
    const int K = size();
    clipped_.resize(static_cast<std::size_t>(3 * K));
    for (int i = 0; i < 3 * K; ++i) {
      if (!std::isfinite(raw[i]))
        throw std::invalid_argument("actions must be finite (world " + std::to_string(i / 3) +
                                    " has " + std::to_string(raw[i]) + ")");
      clipped_[static_cast<std::size_t>(i)] = std::clamp(raw[i], lo_(i % 3), hi_(i % 3));
    }
    const double* actions = clipped_.data();
    pool_.run([&](int w) {
      for (int i = begin(w), e = begin(w + 1); i < e; ++i) {
        const auto u = static_cast<std::size_t>(i);
        float* o = obs + static_cast<std::ptrdiff_t>(i) * SingleLiftCore::kObs;
        if (ended_[u]) {
          ++episode_[u];
          envs_[u]->reset(splitmix64(seed_[u] + 0x9E3779B97F4A7C15ull * episode_[u]), o);
          rew[i] = 0.0;
          term[i] = trunc[i] = false;
          ended_[u] = 0;
          reason_[u].clear();
          continue;
        }
        bool te = false, tr = false;
        rew[i] = envs_[u]->step(actions + 3 * i, o, te, tr);
        term[i] = te;
        trunc[i] = tr;
        ended_[u] = te || tr;
        reason_[u] = envs_[u]->reason();
      }
    });
  }
  const std::vector<std::string>& reasons() const { return reason_; }
  SingleLiftCore& env(int i) { return *envs_.at(static_cast<std::size_t>(i)); }

 private:
  int begin(int w) const { return static_cast<int>(static_cast<long>(w) * size() / pool_.size()); }
  Vec3 lo_ = Vec3::Constant(-std::numeric_limits<double>::infinity());
  Vec3 hi_ = Vec3::Constant(std::numeric_limits<double>::infinity());
  std::vector<double> clipped_;
  Pool pool_;
  std::vector<std::unique_ptr<SingleLiftCore>> envs_;
  std::vector<std::uint64_t> seed_, episode_;
  std::vector<unsigned char> ended_;
  std::vector<std::string> reason_;
};

template <class T>
T* buffer(pyb::array& a, pyb::ssize_t size, const char* what) {
  if (!a.writeable() || a.size() != size || !(a.flags() & pyb::array::c_style))
    throw std::invalid_argument(std::string("internal: bad output buffer ") + what);
  return static_cast<T*>(a.mutable_data());
}

const double* actions_of(const pyb::array_t<double, pyb::array::c_style>& a, pyb::ssize_t size) {
  if (a.size() != size) throw std::invalid_argument("internal: bad action buffer");
  return a.data();
}

}  // namespace

// The options both kinds of episode share, on a bound options class.
template <class Opt>
pyb::class_<Opt> bind_options(pyb::module_& m, const char* name) {
  pyb::class_<Opt> c(m, name);
  c.def(pyb::init<>())
      .def_readwrite("acceleration", &Opt::acceleration)
      .def_readwrite("ground_z", &Opt::ground_z)
      .def_readwrite("wind_range", &Opt::wind_range)
      .def_readwrite("max_steps", &Opt::max_steps)
      .def_readwrite("termination_penalty", &Opt::termination_penalty);
  return c;
}

void bind_envs(pyb::module_& m) {
  bind_options<SingleLiftOptions>(m, "_SingleLiftOptions")
      .def_readwrite("w_p", &SingleLiftOptions::w_p)
      .def_readwrite("w_v", &SingleLiftOptions::w_v)
      .def_readwrite("w_swing", &SingleLiftOptions::w_swing)
      .def_readwrite("w_rate", &SingleLiftOptions::w_rate)
      .def_readwrite("w_u", &SingleLiftOptions::w_u)
      .def_readwrite("max_position_error", &SingleLiftOptions::max_position_error)
      .def_readwrite("max_swing", &SingleLiftOptions::max_swing);

  pyb::class_<SingleLiftCore>(m, "_SingleLiftCore")
      .def(pyb::init<std::shared_ptr<const Scenario>, const SingleLiftOptions&>())
      .def("reset",
           [](SingleLiftCore& c, std::uint64_t seed, pyb::array obs) {
             float* o = buffer<float>(obs, SingleLiftCore::kObs, "obs");
             pyb::gil_scoped_release nogil;
             c.reset(seed, o);
           })
      .def("step",
           [](SingleLiftCore& c, const pyb::array_t<double, pyb::array::c_style>& a,
              pyb::array obs) {
             const double* ap = actions_of(a, 3);
             float* o = buffer<float>(obs, SingleLiftCore::kObs, "obs");
             bool te = false, tr = false;
             double r = 0;
             {
               pyb::gil_scoped_release nogil;
               r = c.step(ap, o, te, tr);
             }
             return pyb::make_tuple(r, te, tr);
           })
      .def_property_readonly("reason", &SingleLiftCore::reason)
      .def_property_readonly("t", &SingleLiftCore::t)
      .def_property_readonly("total_mass", &SingleLiftCore::total_mass)
      .def_property_readonly("g", &SingleLiftCore::g);

  bind_options<CoopOptions>(m, "_CoopOptions")
      .def_readwrite("target_offset", &CoopOptions::target_offset)
      .def_readwrite("w_p", &CoopOptions::w_p)
      .def_readwrite("w_swing", &CoopOptions::w_swing)
      .def_readwrite("w_u", &CoopOptions::w_u)
      .def_readwrite("max_load_error", &CoopOptions::max_load_error)
      .def_readwrite("min_separation", &CoopOptions::min_separation);

  pyb::class_<CoopCore>(m, "_CoopCore")
      .def(pyb::init<std::shared_ptr<const Scenario>, const CoopOptions&>())
      .def_property_readonly("n", &CoopCore::n)
      .def_property_readonly("obs_dim", &CoopCore::obs_dim)
      .def("share", &CoopCore::share)
      .def("reset",
           [](CoopCore& c, std::uint64_t seed, pyb::array obs) {
             float* o = buffer<float>(obs, c.n() * c.obs_dim(), "obs");
             pyb::gil_scoped_release nogil;
             c.reset(seed, o);
           })
      .def("step",
           [](CoopCore& c, const pyb::array_t<double, pyb::array::c_style>& a, pyb::array obs,
              pyb::array rew) {
             const double* ap = actions_of(a, 3 * c.n());
             float* o = buffer<float>(obs, c.n() * c.obs_dim(), "obs");
             double* r = buffer<double>(rew, c.n(), "rewards");
             bool te = false, tr = false;
             {
               pyb::gil_scoped_release nogil;
               c.step(ap, o, r, te, tr);
             }
             return pyb::make_tuple(te, tr);
           })
      .def_property_readonly("reason", &CoopCore::reason)
      .def_property_readonly("t", &CoopCore::t)
      .def_property_readonly("target", &CoopCore::target);

  // Benchmarks (bench/python_bench.py): the C++ single-world rates the Python layers are
  // compared with, measured in this process. Each returns the wall time (s).
  m.def(
      "_bench_cpp_env",
      [](std::shared_ptr<const Scenario> s, const SingleLiftOptions& o, long steps) {
        pyb::gil_scoped_release nogil;
        SingleLiftCore c(s, o);
        float obs[SingleLiftCore::kObs];
        const auto t0 = std::chrono::steady_clock::now();
        c.reset(1, obs);
        const double a[3] = {0.0, 0.0, o.acceleration ? 0.0 : -c.total_mass() * c.g()};
        std::uint64_t episode = 1;
        for (long i = 0; i < steps; ++i) {
          bool te = false, tr = false;
          c.step(a, obs, te, tr);
          if (te || tr) c.reset(++episode, obs);
        }
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      },
      "scenario"_a, "options"_a, "steps"_a);
  m.def(
      "_bench_cpp_run",
      [](std::shared_ptr<const Scenario> s, bool record_log) {
        double wall = 0;
        long ticks = 0;
        {
          pyb::gil_scoped_release nogil;
          const auto t0 = std::chrono::steady_clock::now();
          io::SessionOptions opt;
          opt.record_log = record_log;
          io::RunSession run(*s, std::move(opt));
          // The whole of slung.run but Python: to the end, metrics and summary, no files.
          io::RunOptions ro;
          ro.write_files = false;
          (void)run.finish(ro);
          wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          ticks = run.tick();
        }
        return pyb::make_tuple(wall, ticks);
      },
      "scenario"_a, "record_log"_a = true);

  pyb::class_<VectorCore>(m, "_VectorCore")
      .def(pyb::init<std::shared_ptr<const Scenario>, const SingleLiftOptions&, int, int>())
      .def_property_readonly("num_envs", &VectorCore::size)
      .def_property_readonly("threads", &VectorCore::threads)
      .def("reset",
           [](VectorCore& c, const std::vector<std::uint64_t>& seeds, pyb::array obs) {
             if (static_cast<int>(seeds.size()) != c.size())
               throw std::invalid_argument("one seed per world");
             float* o = buffer<float>(obs, c.size() * SingleLiftCore::kObs, "obs");
             pyb::gil_scoped_release nogil;
             c.reset(seeds, o);
           })
      .def("step",
           [](VectorCore& c,
              const pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>& a,
              pyb::array obs, pyb::array rew, pyb::array term, pyb::array trunc) {
             const double* ap = actions_of(a, 3 * c.size());
             float* o = buffer<float>(obs, c.size() * SingleLiftCore::kObs, "obs");
             double* r = buffer<double>(rew, c.size(), "rewards");
             bool* te = buffer<bool>(term, c.size(), "terminated");
             bool* tr = buffer<bool>(trunc, c.size(), "truncated");
             pyb::gil_scoped_release nogil;
             c.step(ap, o, r, te, tr);
           })
      .def("set_bounds", &VectorCore::set_bounds)
      .def_property_readonly("reasons", &VectorCore::reasons);
}

}  // namespace slung::py
