// example_pd: a PD hover-and-track law with no swing damping, for the single-lift world, built
// outside slung against its installed package. It flies the scenario's waypoints
// (controller.trajectory.waypoints, as the backstepping controller does) through a setpoint that
// moves toward each at v_max, and registers itself as controller.type: example_pd.
#include <slung/scenario/controllers.hpp>
#include <slung/world/single_lift_sim.hpp>

namespace {

struct PdParams {
  double kp = 1.0, kd = 1.8, v_max = 2.0;  // 1/s^2, 1/s, m/s
  double mass = 2.75;                      // kg carried (vehicle + load)
  std::vector<slung::Vec3> waypoints;      // m, {n}
};

class ExamplePd final : public slung::Controller {
 public:
  ExamplePd(const slung::VehicleContext& ctx, const PdParams& p)
      : Controller(ctx), p_(p), x_ref_(ctx.team_p0.at(0)) {}
  void update(const slung::ControlInput& in, slung::ControlOutput& out) override {
    // The setpoint moves toward the current waypoint at most v_max; the next one when reached.
    const slung::Vec3 to = p_.waypoints[wp_] - x_ref_;
    const double step = std::min(to.norm(), p_.v_max * in.dt);
    v_ref_ = to.norm() > 0 ? slung::Vec3(to / to.norm() * step / in.dt) : slung::Vec3::Zero();
    x_ref_ += v_ref_ * in.dt;
    if (step == to.norm() && wp_ + 1 < p_.waypoints.size()) ++wp_;
    // PD on position and velocity, plus the weight (NED: gravity along +z).
    const slung::Vec3 e = x_ref_ - in.meas->p, de = v_ref_ - in.meas->v;
    out.setpoint.force = p_.mass * (p_.kp * e + p_.kd * de - slung::Vec3(0, 0, context().g));
  }
  void signal_names(std::vector<std::string>& c) const override {
    for (const char* n : {"ref.p.x", "ref.p.y", "ref.p.z", "ref.v.x", "ref.v.y", "ref.v.z"})
      c.push_back(n);
  }
  void signals(const slung::VehicleMeasurement&, double, double* out) const override {
    for (int i = 0; i < 3; ++i) out[i] = x_ref_(i), out[3 + i] = v_ref_(i);
  }

 private:
  PdParams p_;
  slung::Vec3 x_ref_, v_ref_ = slung::Vec3::Zero();
  std::size_t wp_ = 0;
};

struct PdSpec final : slung::ControllerSpec {
  PdParams params;
  const char* type() const override { return "example_pd"; }
  std::unique_ptr<slung::Controller> make(const slung::VehicleContext& ctx) const override {
    return std::make_unique<ExamplePd>(ctx, params);
  }
};

// controller: {type: example_pd, kp, kd, v_max, mass, trajectory: {waypoints: [{p}]}}; the
// backstepping controller's other keys may stay in the section, unused.
std::shared_ptr<const slung::ControllerSpec> read(slung::scenario::Section& c,
                                                  const slung::scenario::ControllerWorld& w) {
  using namespace slung::scenario;
  auto s = std::make_shared<PdSpec>();
  s->params.kp = c.number("kp", s->params.kp, positive());
  s->params.kd = c.number("kd", s->params.kd, positive());
  s->params.v_max = c.number("v_max", s->params.v_max, positive());
  s->params.mass =
      c.number("mass", w.single_lift->plant.m_c + w.single_lift->plant.m_L, positive());
  Section t = c.child("trajectory");
  t.choice("type", "waypoints", {"waypoints"});
  for (Section wp : t.list("waypoints")) {
    s->params.waypoints.push_back(wp.vec3("p", w.single_lift->initial.p));
    wp.allow("hold");
    wp.finish();
  }
  if (s->params.waypoints.empty()) t.fail("waypoints", "example_pd needs at least one waypoint");
  for (const char* k : {"accept_radius", "figure8"}) t.allow(k);
  t.finish();
  for (const char* k : {"yaw_deg", "model", "gains", "reference", "shaper", "delayed_feedback",
                        "sigmoid", "open_loop_force"})
    c.allow(k);
  return s;
}

const slung::scenario::ControllerRegistration registration{
    {"example_pd",
     {"single_lift"},
     "PD hover-and-track, no swing damping (an outside example)",
     read,
     {{"ch3_step", {"controller.type=example_pd"}}}}};

}  // namespace
