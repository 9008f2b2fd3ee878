// The compiled part of the Python module `slung` (python/slung/__init__.py is its front end):
// scenarios, run sessions with truth and measurement accessors, Python controllers through the
// Controller interface, the environments' C++ worlds (envs.cpp) and the sweeps' per-seed runs.
// The GIL is released while C++ steps.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <limits>
#include <map>
#include <memory>

#include "envs.hpp"
#include "py_controller.hpp"
#include "slung/io/data_dir.hpp"
#include "slung/io/mcap_export.hpp"
#include "slung/io/run.hpp"
#include "slung/io/session.hpp"
#include "slung/io/sweep.hpp"
#include "slung/scenario/controllers.hpp"
#include "slung/scenario/scenario.hpp"

namespace pyb = pybind11;
using namespace pybind11::literals;

namespace slung::py {

namespace {

using scenario::Scenario;

// Columns as numpy float64 arrays by name, without a copy: each array owns its vector.
pyb::dict columns_to_numpy(io::Series s) {
  pyb::dict d;
  for (std::size_t i = 0; i < s.names.size(); ++i) {
    const auto n = static_cast<pyb::ssize_t>(s.cols[i].size());
    auto* col = new std::vector<double>(std::move(s.cols[i]));
    pyb::capsule owner(col, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    d[pyb::str(s.names[i])] = pyb::array_t<double>(n, col->data(), owner);
  }
  return d;
}

// A Python object kept by C++ code that may outlive the call that gave it: released with the GIL.
struct PyRef {
  pyb::object obj;
  explicit PyRef(pyb::object o) : obj(std::move(o)) {}
  ~PyRef() {
    pyb::gil_scoped_acquire gil;
    obj = pyb::object();
  }
};

// A run session with Python controllers (slung.Simulation's engine).
class Session {
 public:
  Session(std::shared_ptr<const Scenario> s, const pyb::dict& controllers, bool record_log)
      : scenario_(std::move(s)), stop_(std::make_shared<io::StopRequest>()) {
    io::SessionOptions opt;
    opt.record_log = record_log;
    opt.stop = stop_;
    const int n = scenario::vehicle_count(*scenario_);
    opt.controllers.resize(static_cast<std::size_t>(n));
    for (auto item : controllers) {
      const int k = item.first.cast<int>();
      if (k < 0 || k >= n)
        throw pyb::index_error("no vehicle " + std::to_string(k) + " (the scenario has " +
                               std::to_string(n) + ")");
      if (!pyb::hasattr(item.second, "update"))
        throw pyb::type_error("a controller needs a method update(t, measurement, inbox)");
      auto ref = std::make_shared<PyRef>(pyb::reinterpret_borrow<pyb::object>(item.second));
      auto stop = stop_;
      opt.controllers[static_cast<std::size_t>(k)] = [ref, stop](const VehicleContext& ctx) {
        return std::unique_ptr<Controller>(std::make_unique<PyController>(ctx, ref->obj, stop));
      };
    }
    run_ = std::make_unique<io::RunSession>(*scenario_, std::move(opt));
  }

  long step(long n) {
    pyb::gil_scoped_release nogil;
    return run_->step(n);
  }
  long step_control() {
    pyb::gil_scoped_release nogil;
    return run_->step_control();
  }
  pyb::tuple finish(const std::string& out) {
    io::RunResult r;
    {
      pyb::gil_scoped_release nogil;
      io::RunOptions opt;
      opt.out_dir = out;
      opt.write_files = !out.empty();
      r = run_->finish(opt);
    }
    return pyb::make_tuple(r.ok, r.error, r.summary, r.metrics);
  }
  // The log so far (copies), or after finish() the log itself (no copy; the session's is then
  // empty).
  pyb::dict log() const { return columns_to_numpy(run_->series()); }
  pyb::dict take_log() { return columns_to_numpy(run_->release_series()); }
  pyb::dict truth(int k) {
    const PlatformTruth x = run_->truth(k);
    pyb::dict d;
    d["p"] = Vec3(x.p);
    d["v"] = Vec3(x.v);
    d["a"] = Vec3(x.a);
    d["R"] = Mat3(x.R);
    const Quat q(x.R);
    d["q"] = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    d["omega_b"] = Vec3(x.omega_b);
    d["wire_n"] = Vec3(x.wire_n);
    d["tension"] = x.tension;
    d["cable_force"] = Vec3(x.cable_force);
    d["load_offset"] = Vec3(x.load_offset);
    d["battery_soc"] = x.battery_soc;
    return d;
  }
  io::RunSession& run() { return *run_; }
  const Scenario& scenario() const { return *scenario_; }

 private:
  std::shared_ptr<const Scenario> scenario_;
  std::shared_ptr<io::StopRequest> stop_;
  std::unique_ptr<io::RunSession> run_;
};

std::vector<std::string> bundled_names() {
  std::vector<std::string> out;
  const std::string dir = io::bundled_scenario_dir();
  if (dir.empty()) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

}  // namespace slung::py

PYBIND11_MODULE(_slung, m) {
  using namespace slung;
  using namespace slung::py;
  m.doc() = "slung's compiled core (use the package `slung`)";

  // scenario::ScenarioError -> slung.ScenarioError (python/slung/errors.py parses file, line, key).
  pyb::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const scenario::ScenarioError& e) {
      try {
        pyb::object cls = pyb::module_::import("slung.errors").attr("ScenarioError");
        pyb::object inst = cls(e.what());
        PyErr_SetObject(cls.ptr(), inst.ptr());
      } catch (...) {
        PyErr_SetString(PyExc_ValueError, e.what());
      }
    } catch (const io::RunFolderError& e) {
      try {
        pyb::object cls = pyb::module_::import("slung.errors").attr("RunFolderError");
        PyErr_SetObject(cls.ptr(), cls(e.what()).ptr());
      } catch (...) {
        PyErr_SetString(PyExc_ValueError, e.what());
      }
    }
  });

  // A run folder -> an MCAP file (slung convert DIR --to mcap); the same bytes as the CLI's.
  m.def(
      "_convert_mcap",
      [](const std::string& dir, const std::string& out, const std::string& compression) {
        const auto c = io::mcap::parse_compression(compression);
        if (!c)
          throw pyb::value_error("compression must be 'zstd', 'lz4' or 'none', not '" +
                                 compression + "'");
        io::McapStats st;
        {
          pyb::gil_scoped_release nogil;
          st = io::convert_run_to_mcap(dir, out, {*c});
        }
        return pyb::make_tuple(st.bytes, st.messages, st.channels, st.seconds);
      },
      "dir"_a, "out"_a, "compression"_a);

  m.def("_add_data_dir", &io::add_data_dir, "dir"_a);
  m.def("data_dir", &io::data_dir, "The data folder in use (share/slung), or '' when none");
  m.def("bundled_scenarios", &bundled_names, "Names of the bundled scenarios");
  m.def("controller_types", [] {
    std::vector<std::string> out;
    for (const auto& t : scenario::controller_types()) out.push_back(t.name);
    return out;
  });

  pyb::class_<scenario::Scenario, std::shared_ptr<scenario::Scenario>>(m, "Scenario")
      .def_readonly("name", &scenario::Scenario::name)
      .def_readonly("description", &scenario::Scenario::description)
      .def_readonly("family", &scenario::Scenario::family)
      .def_readonly("file", &scenario::Scenario::file)
      .def_readonly("seed", &scenario::Scenario::seed)
      .def_property_readonly("vehicles",
                             [](const scenario::Scenario& s) { return scenario::vehicle_count(s); })
      .def_property_readonly("duration",
                             [](const scenario::Scenario& s) { return scenario::duration(s); })
      .def_property_readonly("yaml",
                             [](const scenario::Scenario& s) { return scenario::resolved_yaml(s); })
      .def("__repr__", [](const scenario::Scenario& s) {
        return "<slung.Scenario " + s.name + " (" + s.family + ", seed " + std::to_string(s.seed) +
               ")>";
      });
  m.def(
      "_load",
      [](const std::string& arg, const std::vector<std::string>& sets, long long seed) {
        return std::make_shared<scenario::Scenario>(
            scenario::load_scenario(io::resolve_scenario(arg), sets, seed));
      },
      "name_or_path"_a, "overrides"_a, "seed"_a);
  m.def(
      "_with_seed",
      [](const scenario::Scenario& s, std::uint64_t seed) {
        return std::make_shared<scenario::Scenario>(scenario::with_seed(s, seed));
      },
      "scenario"_a, "seed"_a);

  pyb::class_<VehicleMeasurement>(m, "Measurement",
                                  "What one vehicle's agent knows ({n} NED, SI units)")
      .def_readonly("t", &VehicleMeasurement::t)
      .def_readonly("p", &VehicleMeasurement::p)
      .def_readonly("v", &VehicleMeasurement::v)
      .def_readonly("acc", &VehicleMeasurement::acc)
      .def_readonly("euler", &VehicleMeasurement::euler)
      .def_readonly("tension", &VehicleMeasurement::tension)
      .def_property_readonly("fix",
                             [](const VehicleMeasurement& x) { return static_cast<int>(x.fix); })
      .def_readonly("gnss_age", &VehicleMeasurement::gnss_age)
      .def_readonly("wire_n", &VehicleMeasurement::wire_n)
      .def_readonly("wire_t", &VehicleMeasurement::wire_t)
      .def_readonly("battery_soc", &VehicleMeasurement::battery_soc)
      .def_readonly("battery_v", &VehicleMeasurement::battery_v)
      .def_readonly("cable_force", &VehicleMeasurement::cable_force)
      .def_readonly("exact", &VehicleMeasurement::exact)
      .def_readonly("load_offset", &VehicleMeasurement::load_offset)
      .def_readonly("load_angles", &VehicleMeasurement::load_angles)
      .def_readonly("load_rates", &VehicleMeasurement::load_rates)
      .def_readonly("gnss_valid", &VehicleMeasurement::gnss_valid)
      .def_readonly("pilot_abort", &VehicleMeasurement::pilot_abort)
      .def_readonly("catches", &VehicleMeasurement::catches)
      .def_readonly("misses", &VehicleMeasurement::misses)
      .def("__repr__", [](const VehicleMeasurement& x) {
        return "<slung.Measurement t=" + std::to_string(x.t) + ">";
      });

  pyb::class_<Message>(m, "Message", "A radio or team-bus message")
      .def_property_readonly("type", [](const Message& x) { return static_cast<int>(x.type); })
      .def_readonly("sender", &Message::from)
      .def_readonly("to", &Message::to)
      .def_readonly("t_sent", &Message::t_sent)
      .def_readonly("t_arrive", &Message::t_arrive)
      .def_property_readonly("data", [](const Message& x) {
        return pyb::array_t<double>(static_cast<pyb::ssize_t>(x.count), x.data.data());
      });

  pyb::class_<Setpoint>(m, "Setpoint", "What an agent commands its autopilot")
      .def(pyb::init([](const Vec3& force, double yaw, bool hold_yaw, bool release) {
             Setpoint s;
             s.force = force;
             s.yaw = yaw;
             s.hold_yaw = hold_yaw;
             s.release = release;
             return s;
           }),
           "force"_a = Vec3::Zero(), "yaw"_a = 0.0, "hold_yaw"_a = false, "release"_a = false)
      .def_static(
          "attitude_thrust",
          [](const Eigen::Vector4d& q_wxyz, double thrust) {
            Setpoint s;
            s.kind = Setpoint::Kind::kAttitudeThrust;
            s.attitude = Quat(q_wxyz(0), q_wxyz(1), q_wxyz(2), q_wxyz(3)).normalized();
            s.thrust = thrust;
            return s;
          },
          "q_wxyz"_a, "thrust"_a)
      .def_readwrite("force", &Setpoint::force)
      .def_readwrite("yaw", &Setpoint::yaw)
      .def_readwrite("hold_yaw", &Setpoint::hold_yaw)
      .def_readwrite("thrust", &Setpoint::thrust)
      .def_readwrite("release", &Setpoint::release);

  pyb::class_<Session>(m, "_Session")
      .def(pyb::init<std::shared_ptr<const scenario::Scenario>, const pyb::dict&, bool>(),
           "scenario"_a, "controllers"_a, "record_log"_a = true)
      .def("step", &Session::step, "n"_a)
      .def("step_control", &Session::step_control)
      .def("finish", &Session::finish, "out"_a)
      .def("log", &Session::log)
      .def("take_log", &Session::take_log)
      .def("truth", &Session::truth, "k"_a)
      .def("load_position", [](Session& s) { return Vec3(s.run().load_position()); })
      .def("measurement", [](Session& s, int k) { return s.run().measurement(k); })
      .def_property_readonly("columns", [](Session& s) { return s.run().columns(); })
      .def_property_readonly("finished", [](Session& s) { return s.run().finished(); })
      .def_property_readonly("failed", [](Session& s) { return s.run().failed(); })
      .def_property_readonly("error", [](Session& s) { return s.run().error(); })
      .def_property_readonly("t", [](Session& s) { return s.run().t(); })
      .def_property_readonly("tick", [](Session& s) { return s.run().tick(); })
      .def_property_readonly("total_steps", [](Session& s) { return s.run().total_steps(); })
      .def_property_readonly("dt", [](Session& s) { return s.run().dt(); })
      .def_property_readonly("control_every", [](Session& s) { return s.run().control_every(); })
      .def_property_readonly("vehicles", [](Session& s) { return s.run().vehicles(); });

  // Sweeps (python/slung/sweep.py): one seed as `slung sweep` runs it, and sweep.json from the
  // runs a front end gathered (Dask tasks, threads), and slung merge.
  m.def("_resolve", &io::resolve_scenario, "name_or_path"_a);
  m.def(
      "_sweep_seed",
      [](const std::string& file, const std::vector<std::string>& overrides, std::uint64_t seed) {
        io::SweepRun r;
        {
          pyb::gil_scoped_release nogil;
          r = io::run_sweep_seed(file, overrides, seed);
        }
        return io::sweep_run_json(r).dump();
      },
      "file"_a, "overrides"_a, "seed"_a);
  m.def(
      "_sweep_result",
      [](const std::string& file, const std::vector<std::string>& overrides,
         const std::vector<std::string>& runs, double wall_time_s, int jobs,
         const std::string& out) {
        io::SweepResult r;
        r.scenario = scenario::load_scenario(file, overrides).name;
        r.overrides = overrides;
        for (const std::string& j : runs)
          r.runs.push_back(io::sweep_run_from_json(nlohmann::json::parse(j)));
        r.seeds_total = static_cast<int>(r.runs.size());
        r.first_seed = r.runs.empty() ? 1 : r.runs.front().seed;
        r.wall_time_s = wall_time_s;
        r.jobs = jobs;
        io::tally(r);
        if (!out.empty()) io::write_sweep_json(r, out);
        return io::sweep_json(r);
      },
      "file"_a, "overrides"_a, "runs"_a, "wall_time_s"_a, "jobs"_a, "out"_a);
  m.def(
      "_merge",
      [](const std::vector<std::string>& dirs, const std::string& out) {
        io::SweepResult r;
        try {
          r = io::merge_sweeps(dirs);
        } catch (const io::MergeError& e) {
          throw pyb::value_error(e.what());
        }
        if (!out.empty()) io::write_sweep_json(r, out);
        return io::sweep_json(r);
      },
      "dirs"_a, "out"_a);

  bind_envs(m);
}
