// The agent / plant boundary: controllers registered from outside slung (here, from the test)
// are created by controller.type; an attitude + thrust setpoint flies; the team bus reaches the
// later agents in the same tick while the radio takes its latency.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "slung/io/run.hpp"
#include "slung/scenario/controllers.hpp"
#include "slung/scenario/scenario.hpp"

using namespace slung;

namespace {

// Hovers by attitude + thrust: level, the weight of the vehicle and its load (thrust param).
class AttitudeHover final : public Controller {
 public:
  AttitudeHover(const VehicleContext& ctx, double thrust) : Controller(ctx), thrust_(thrust) {}
  void update(const ControlInput&, ControlOutput& out) override {
    out.setpoint.kind = Setpoint::Kind::kAttitudeThrust;
    out.setpoint.attitude = Quat::Identity();
    out.setpoint.thrust = thrust_;
  }

 private:
  double thrust_;
};

struct AttitudeHoverSpec final : ControllerSpec {
  double thrust = 0.0;
  const char* type() const override { return "test_attitude_hover"; }
  std::unique_ptr<Controller> make(const VehicleContext& ctx) const override {
    return std::make_unique<AttitudeHover>(ctx, thrust);
  }
};

// Counts its control ticks; vehicle 0 posts its count on the team bus and broadcasts it on the
// radio; every other vehicle records the last count each channel brought and when.
class BusProbe final : public Controller {
 public:
  explicit BusProbe(const VehicleContext& ctx) : Controller(ctx) {}
  void receive(const Message& msg) override {
    if (msg.type == MessageType::kCommand) bus_count_ = msg.data[0];
    if (msg.type == MessageType::kHeartbeat) radio_count_ = msg.data[0];
  }
  void publish(const ControlInput&, ControlOutput& out) override {
    if (context().index != 0) return;
    Message m;
    m.type = MessageType::kHeartbeat;
    m.from = context().node;
    m.data[0] = static_cast<double>(ticks_);
    out.send(m);
  }
  void update(const ControlInput&, ControlOutput& out) override {
    out.setpoint.force = Vec3(0, 0, -2.0 * context().mass * context().g);  // weight + load share
    out.setpoint.hold_yaw = true;
    if (context().index == 0) {
      Message m;
      m.type = MessageType::kCommand;
      m.from = context().node;
      m.data[0] = static_cast<double>(ticks_);
      out.post(m);
    } else {
      // What this vehicle knows of vehicle 0's count at its own update of the same tick.
      bus_lag_ = std::max(bus_lag_, static_cast<double>(ticks_) - bus_count_);
      radio_lag_ = std::max(radio_lag_, static_cast<double>(ticks_) - radio_count_);
    }
    ++ticks_;
  }
  double bus_lag_ = 0.0, radio_lag_ = 0.0;

 private:
  long ticks_ = 0;
  double bus_count_ = -1.0, radio_count_ = -1.0;
};

struct BusProbeSpec final : ControllerSpec {
  const char* type() const override { return "test_bus_probe"; }
  std::unique_ptr<Controller> make(const VehicleContext& ctx) const override {
    return std::make_unique<BusProbe>(ctx);
  }
};

const scenario::ControllerRegistration kHover{
    {"test_attitude_hover",
     {"multibody"},
     "test: level attitude, constant thrust",
     [](scenario::Section& c, const scenario::ControllerWorld&) {
       auto s = std::make_shared<AttitudeHoverSpec>();
       s->thrust = c.required_number("thrust", scenario::positive());
       return std::shared_ptr<const ControllerSpec>(s);
     },
     {}}};
const scenario::ControllerRegistration kProbe{
    {"test_bus_probe",
     {"multibody"},
     "test: team bus and radio timing",
     [](scenario::Section&, const scenario::ControllerWorld&) {
       return std::shared_ptr<const ControllerSpec>(std::make_shared<BusProbeSpec>());
     },
     {}}};

scenario::Scenario hover(const std::vector<std::string>& sets) {
  return scenario::load_scenario(io::resolve_scenario("contract/multibody_hover"), sets);
}

}  // namespace

// Level attitude with thrust = (2.5 + 0.25) kg g holds the vehicle and its hanging load: the
// altitude moves < 1 cm in 10 s. Without drag, a 5 % larger thrust climbs at z'' = -0.05 g:
// -24.5 m in 10 s (NED: up is -z).
TEST(Agent, AttitudeThrustSetpointFlies) {
  const double T = 2.75 * 9.81;
  for (const double scale : {1.0, 1.05}) {
    const scenario::Scenario sc =
        hover({"controller.type=test_attitude_hover",
               "controller.thrust=" + std::to_string(scale * T), "uavs[0].drag.quadratic=0"});
    MultibodySim sim(sc.multibody, 1);
    const double z0 = mb_position(sim.model().mb, sim.state().x, 0).z();
    while (!sim.done()) ASSERT_FALSE(sim.step().has_value());
    const double dz = mb_position(sim.model().mb, sim.state().x, 0).z() - z0;
    std::printf("[measured] attitude + thrust %.2f x weight: altitude change %.4f m in 10 s\n",
                scale, dz);
    if (scale == 1.0)
      EXPECT_LT(std::abs(dz), 0.01);
    else
      EXPECT_NEAR(dz, -0.5 * 0.05 * 9.81 * 100.0, 1.5);
  }
}

// A missing required parameter of an outside type: the usual FILE:LINE: key error.
TEST(Agent, OutsideTypeRequiredParameter) {
  try {
    hover({"controller.type=test_attitude_hover"});
    FAIL() << "no error";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'controller.thrust'"), std::string::npos) << e.what();
  }
}

// The team bus reaches vehicle 1 in the tick vehicle 0 posted (lag 0 control ticks); the radio
// (50 ms latency, 10 ms control period) brings vehicle 0's broadcast 5 ticks late.
TEST(Agent, TeamBusIsInstantRadioHasLatency) {
  scenario::Scenario sc = scenario::load_scenario(
      io::resolve_scenario("ch7_design2"), {"controller=type: test_bus_probe", "links.type=radio",
                                            "links.latency=0.05", "sim.duration=2"});
  MultibodySim sim(sc.multibody, 1);
  while (!sim.done()) ASSERT_FALSE(sim.step().has_value());
  for (int k = 1; k < sim.vehicles(); ++k) {
    const auto& p = dynamic_cast<const BusProbe&>(sim.agent(k).controller());
    std::printf("[measured] vehicle %d: team bus lag %.0f, radio lag %.0f control ticks\n", k,
                p.bus_lag_, p.radio_lag_);
    EXPECT_EQ(p.bus_lag_, 0.0) << "vehicle " << k;
    EXPECT_EQ(p.radio_lag_, 5.0) << "vehicle " << k;
  }
}
