#include "py_controller.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>

namespace slung::py {

namespace {

std::string python_traceback(pyb::error_already_set& e) {
  try {
    pyb::module_ tb = pyb::module_::import("traceback");
    pyb::list lines = tb.attr("format_exception")(e.type(), e.value(), e.trace());
    std::string s;
    for (pyb::handle l : lines) s += l.cast<std::string>();
    while (!s.empty() && s.back() == '\n') s.pop_back();
    return s;
  } catch (...) {
    return e.what();
  }
}

Vec3 vec3_from(pyb::handle h, const char* what) {
  pyb::array_t<double, pyb::array::forcecast> a;
  try {
    a = pyb::array_t<double, pyb::array::forcecast>::ensure(h);
  } catch (...) {
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    throw std::invalid_argument(std::string(what) + " must be 3 numbers (got " +
                                pyb::repr(h).cast<std::string>() + ")");
  const Vec3 v(a.at(0), a.at(1), a.at(2));
  if (!v.allFinite())
    throw std::invalid_argument(std::string(what) + " must be finite (got " +
                                pyb::repr(h).cast<std::string>() + ")");
  return v;
}

double number_from(pyb::handle h, const char* what) {
  double v = 0;
  try {
    v = pyb::cast<double>(h);
  } catch (...) {
    throw std::invalid_argument(std::string(what) + " must be a number");
  }
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " must be finite");
  return v;
}

}  // namespace

Setpoint setpoint_from_python(pyb::handle h, const Setpoint& last) {
  if (pyb::isinstance<Setpoint>(h)) {
    const Setpoint sp = h.cast<Setpoint>();
    if (!sp.force.allFinite() || !std::isfinite(sp.yaw) || !std::isfinite(sp.thrust) ||
        !sp.attitude.coeffs().allFinite())
      throw std::invalid_argument("the setpoint has a non-finite value");
    return sp;
  }
  if (h.is_none()) return last;
  Setpoint sp;
  if (pyb::isinstance<pyb::dict>(h)) {
    pyb::dict d = pyb::reinterpret_borrow<pyb::dict>(h);
    for (auto item : d) {
      const std::string k = pyb::str(item.first);
      if (k != "force" && k != "yaw" && k != "hold_yaw" && k != "release" && k != "attitude" &&
          k != "thrust")
        throw std::invalid_argument("setpoint key '" + k +
                                    "' unknown (expected force, yaw, hold_yaw, release, "
                                    "attitude, thrust)");
    }
    if (d.contains("attitude")) {
      sp.kind = Setpoint::Kind::kAttitudeThrust;
      pyb::array_t<double, pyb::array::forcecast> q =
          pyb::array_t<double, pyb::array::forcecast>::ensure(d["attitude"]);
      if (!q || q.ndim() != 1 || q.shape(0) != 4)
        throw std::invalid_argument("setpoint 'attitude' must be a quaternion [w, x, y, z]");
      sp.attitude = Quat(q.at(0), q.at(1), q.at(2), q.at(3));
      if (!sp.attitude.coeffs().allFinite() || sp.attitude.norm() < 1e-9)
        throw std::invalid_argument("setpoint 'attitude' must be a finite, non-zero quaternion");
      sp.attitude.normalize();
      if (!d.contains("thrust"))
        throw std::invalid_argument("an attitude setpoint needs 'thrust' (N)");
      sp.thrust = number_from(d["thrust"], "setpoint 'thrust'");
    } else {
      if (!d.contains("force"))
        throw std::invalid_argument("a setpoint dict needs 'force' (N, NED) or 'attitude'");
      sp.force = vec3_from(d["force"], "setpoint 'force'");
    }
    if (d.contains("yaw")) sp.yaw = number_from(d["yaw"], "setpoint 'yaw'");
    if (d.contains("hold_yaw")) sp.hold_yaw = pyb::bool_(d["hold_yaw"]);
    if (d.contains("release")) sp.release = pyb::bool_(d["release"]);
    return sp;
  }
  sp.force = vec3_from(h, "the setpoint (a force, N, NED)");
  return sp;
}

pyb::dict context_to_python(const VehicleContext& ctx) {
  pyb::dict d;
  d["index"] = ctx.index;
  d["node"] = ctx.node;
  d["vehicles"] = ctx.vehicles;
  d["mass"] = ctx.mass;
  d["g"] = ctx.g;
  d["period"] = ctx.period;
  pyb::list p0, v0;
  for (const Vec3& p : ctx.team_p0) p0.append(pyb::make_tuple(p.x(), p.y(), p.z()));
  for (const Vec3& v : ctx.team_v0) v0.append(pyb::make_tuple(v.x(), v.y(), v.z()));
  d["team_p0"] = p0;
  d["team_v0"] = v0;
  return d;
}

PyController::PyController(const VehicleContext& ctx, pyb::object obj,
                           std::shared_ptr<io::StopRequest> stop)
    : Controller(ctx), obj_(std::move(obj)), stop_(std::move(stop)) {
  // Until its first update the autopilot holds the vehicle's weight.
  last_ = Controller::initial_setpoint();
  inbox_.reserve(64);
  pyb::gil_scoped_acquire gil;
  if (pyb::hasattr(obj_, "start")) {
    try {
      obj_.attr("start")(context_to_python(ctx));
    } catch (pyb::error_already_set& e) {
      stop_->request("uav" + std::to_string(ctx.index + 1) +
                     "'s Python controller raised in start():\n" + python_traceback(e));
    }
  }
}

PyController::~PyController() {
  pyb::gil_scoped_acquire gil;
  obj_ = pyb::object();
}

void PyController::receive(const Message& msg) {
  inbox_.push_back(msg);
}

void PyController::update(const ControlInput& in, ControlOutput& out) {
  out.setpoint = last_;
  if (stop_->requested) return;
  pyb::gil_scoped_acquire gil;
  ++calls_;
  try {
    pyb::list inbox;
    for (const Message& m : inbox_) inbox.append(pyb::cast(m));
    inbox_.clear();
    pyb::object r = obj_.attr("update")(in.t, pyb::cast(*in.meas), inbox);
    last_ = setpoint_from_python(r, last_);
    out.setpoint = last_;
  } catch (pyb::error_already_set& e) {
    stop_->request("uav" + std::to_string(context().index + 1) +
                   "'s Python controller raised at t = " + std::to_string(in.t) + " s:\n" +
                   python_traceback(e));
  } catch (const std::exception& e) {
    stop_->request("uav" + std::to_string(context().index + 1) +
                   "'s Python controller returned a bad setpoint at t = " + std::to_string(in.t) +
                   " s: " + e.what());
  }
}

}  // namespace slung::py
