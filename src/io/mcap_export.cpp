#include "slung/io/mcap_export.hpp"

#include <fmt/compile.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "slung/io/atomic_file.hpp"
#include "slung/io/cdr.hpp"
#include "slung/io/log_csv.hpp"
#include "slung/io/ros_frames.hpp"

namespace slung::io {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// ---- ROS 2 message definitions (ros2msg: the type's text, then each type it uses) ----------

constexpr const char* kSep =
    "================================================================================\n";

const char* const kTime = "int32 sec\nuint32 nanosec\n";
const char* const kHeader = "builtin_interfaces/Time stamp\nstring frame_id\n";
const char* const kPoint = "float64 x\nfloat64 y\nfloat64 z\n";
const char* const kQuaternion = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
const char* const kVector3 = "float64 x\nfloat64 y\nfloat64 z\n";
const char* const kPose = "Point position\nQuaternion orientation\n";
const char* const kTwist = "Vector3 linear\nVector3 angular\n";
const char* const kWrench = "Vector3 force\nVector3 torque\n";

std::string msg_def(const std::string& main,
                    const std::vector<std::pair<const char*, const char*>>& deps) {
  std::string s = main;
  for (const auto& [name, text] : deps) s += std::string(kSep) + "MSG: " + name + "\n" + text;
  return s;
}

std::string pose_stamped_def() {
  return msg_def("std_msgs/Header header\nPose pose\n",
                 {{"std_msgs/Header", kHeader},
                  {"builtin_interfaces/Time", kTime},
                  {"geometry_msgs/Pose", kPose},
                  {"geometry_msgs/Point", kPoint},
                  {"geometry_msgs/Quaternion", kQuaternion}});
}

std::string odometry_def() {
  return msg_def(
      "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
      "geometry_msgs/TwistWithCovariance twist\n",
      {{"std_msgs/Header", kHeader},
       {"builtin_interfaces/Time", kTime},
       {"geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
       {"geometry_msgs/Pose", kPose},
       {"geometry_msgs/Point", kPoint},
       {"geometry_msgs/Quaternion", kQuaternion},
       {"geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n"},
       {"geometry_msgs/Twist", kTwist},
       {"geometry_msgs/Vector3", kVector3}});
}

std::string wrench_stamped_def() {
  return msg_def("std_msgs/Header header\nWrench wrench\n", {{"std_msgs/Header", kHeader},
                                                             {"builtin_interfaces/Time", kTime},
                                                             {"geometry_msgs/Wrench", kWrench},
                                                             {"geometry_msgs/Vector3", kVector3}});
}

}  // namespace

// slung_msgs/msg/Setpoint (docs/mcap.md carries the same text).
const char* const kSetpointMsg =
    "# What a multirotor's controller commanded, and what its rotors applied (slung log.csv\n"
    "# uavK.cmd.F and uavK.thrust), in the world frame of the header (ENU), newtons.\n"
    "std_msgs/Header header\n"
    "geometry_msgs/Vector3 force\n"
    "float64 thrust\n"
    "geometry_msgs/Vector3 applied\n";

namespace {

std::string setpoint_def() {
  return msg_def(kSetpointMsg, {{"std_msgs/Header", kHeader},
                                {"builtin_interfaces/Time", kTime},
                                {"geometry_msgs/Vector3", kVector3}});
}

// ---- JSON schemas of the Foxglove messages used (the fields written below) -----------------

json num() {
  return {{"type", "number"}};
}
json integer() {
  return {{"type", "integer"}};
}
json str() {
  return {{"type", "string"}};
}
json boolean() {
  return {{"type", "boolean"}};
}
json object(json props) {
  // (nlohmann makes {} a null, not an empty object.)
  if (props.is_null()) props = json::object();
  json j = {{"type", "object"}, {"properties", std::move(props)}};
  return j;
}
json array_of(json items) {
  return {{"type", "array"}, {"items", std::move(items)}};
}
json time_schema() {
  return object({{"sec", integer()}, {"nsec", integer()}});
}
json vec3_schema() {
  return object({{"x", num()}, {"y", num()}, {"z", num()}});
}
json quat_schema() {
  return object({{"x", num()}, {"y", num()}, {"z", num()}, {"w", num()}});
}
json pose_schema() {
  return object({{"position", vec3_schema()}, {"orientation", quat_schema()}});
}
json color_schema() {
  return object({{"r", num()}, {"g", num()}, {"b", num()}, {"a", num()}});
}
json titled(const char* title, json j) {
  j["title"] = title;
  j["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return j;
}

json frame_transforms_schema() {
  return titled("foxglove.FrameTransforms",
                object({{"transforms", array_of(object({{"timestamp", time_schema()},
                                                        {"parent_frame_id", str()},
                                                        {"child_frame_id", str()},
                                                        {"translation", vec3_schema()},
                                                        {"rotation", quat_schema()}}))}}));
}

json scene_update_schema() {
  const json shape =
      object({{"pose", pose_schema()}, {"size", vec3_schema()}, {"color", color_schema()}});
  json cylinder = shape;
  cylinder["properties"]["bottom_scale"] = num();
  cylinder["properties"]["top_scale"] = num();
  const json line = object({{"type", integer()},
                            {"pose", pose_schema()},
                            {"thickness", num()},
                            {"scale_invariant", boolean()},
                            {"points", array_of(vec3_schema())},
                            {"color", color_schema()},
                            {"colors", array_of(color_schema())},
                            {"indices", array_of(integer())}});
  const json entity = object({{"timestamp", time_schema()},
                              {"frame_id", str()},
                              {"id", str()},
                              {"lifetime", time_schema()},
                              {"frame_locked", boolean()},
                              {"metadata", array_of(object({{"key", str()}, {"value", str()}}))},
                              {"arrows", array_of(object({}))},
                              {"cubes", array_of(shape)},
                              {"spheres", array_of(shape)},
                              {"cylinders", array_of(cylinder)},
                              {"lines", array_of(line)},
                              {"triangles", array_of(object({}))},
                              {"texts", array_of(object({}))},
                              {"models", array_of(object({}))}});
  return titled("foxglove.SceneUpdate",
                object({{"deletions", array_of(object({}))}, {"entities", array_of(entity)}}));
}

json log_schema() {
  return titled("foxglove.Log", object({{"timestamp", time_schema()},
                                        {"level", integer()},
                                        {"message", str()},
                                        {"name", str()},
                                        {"file", str()},
                                        {"line", integer()}}));
}

json event_schema() {
  json j = titled("slung.Event", object({{"t", num()}, {"kind", str()}, {"what", str()}}));
  j["description"] = "An event of summary.json (events), at its time";
  return j;
}

// ---- Times --------------------------------------------------------------------------------

std::uint64_t to_ns(double t) {
  return t <= 0 ? 0 : static_cast<std::uint64_t>(std::llround(t * 1e9));
}

// ---- Row layout: which columns make which message -----------------------------------------

struct Body {
  std::string name;   // log entity and frame id: uav1, load, fw, net
  std::string topic;  // pose topic root: /uav1, /load, /fixed_wing, /net
  bool multirotor = false;
  int p = -1, v = -1, att = -1, omega = -1, cmd = -1, thrust = -1;  // first column of each
  std::uint16_t pose_ch = 0, odom_ch = 0, setpoint_ch = 0;
};

struct Cable {
  std::string name;
  int tension = -1, a = -1, b = -1;
  std::uint16_t wrench_ch = 0;
};

// One /log/ENTITY channel: a JSON template whose holes are column values.
struct LogChannel {
  std::string entity;
  std::vector<std::string> text;  // text[i] comes before value i; text.back() closes it
  std::vector<int> cols;
  std::uint16_t ch = 0;
};

// The nested JSON template of one entity's columns (ENTITY.A.B -> {"A": {"B": v}}). A name
// that is both a value and a prefix of another (A and A.B) keeps its dotted rest flat.
struct Node {
  int col = -1;
  std::vector<std::pair<std::string, Node>> kids;
  Node* child(const std::string& k) {
    for (auto& [name, n] : kids)
      if (name == k) return &n;
    kids.push_back({k, Node{}});
    return &kids.back().second;
  }
};

Node* find_kid(Node& n, const std::string& k) {
  for (auto& [name, kid] : n.kids)
    if (name == k) return &kid;
  return nullptr;
}

void insert(Node& root, const std::string& rest, int col) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = rest.find('.', start);
    parts.push_back(rest.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  Node* n = &root;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Node* k = find_kid(*n, parts[i]);
    const bool last = i + 1 == parts.size();
    if ((last && k) || (!last && k && k->col >= 0)) {
      root.child(rest)->col = col;  // a clash of a value and a prefix: the rest as one flat key
      return;
    }
    n = k ? k : n->child(parts[i]);
    if (last) n->col = col;
  }
}

// The fields of n, each as ,"name":VALUE (a hole for a column) or a nested object.
void emit_fields(const Node& n, LogChannel& out, std::string& pending, bool leading_comma) {
  bool first = !leading_comma;
  for (const auto& [name, k] : n.kids) {
    if (!first) pending += ',';
    pending += json(name).dump();
    pending += ':';
    first = false;
    if (k.col >= 0) {
      out.text.push_back(pending);
      out.cols.push_back(k.col);
      pending.clear();
    } else {
      pending += "{";
      emit_fields(k, out, pending, false);
      pending += "}";
    }
  }
}

json tree_schema(const Node& n, const std::vector<std::string>& names) {
  json props = json::object();
  for (const auto& [name, k] : n.kids) {
    if (k.col >= 0) {
      json leaf = num();
      leaf["description"] = names[static_cast<std::size_t>(k.col)];
      props[name] = leaf;
    } else {
      props[name] = tree_schema(k, names);
    }
  }
  return object(props);
}

// ---- Output helpers -------------------------------------------------------------------------

using Buf = fmt::memory_buffer;

void put_num(Buf& b, double v) {
  fmt::format_to(fmt::appender(b), FMT_COMPILE("{}"), v);
}
void put_vec(Buf& b, const Vec3& v) {
  fmt::format_to(fmt::appender(b), FMT_COMPILE(R"({{"x":{},"y":{},"z":{}}})"), v.x(), v.y(), v.z());
}
void put_quat(Buf& b, const Quat& q) {
  fmt::format_to(fmt::appender(b), FMT_COMPILE(R"({{"x":{},"y":{},"z":{},"w":{}}})"), q.x(), q.y(),
                 q.z(), q.w());
}
void put_time(Buf& b, std::uint64_t ns) {
  fmt::format_to(fmt::appender(b), FMT_COMPILE(R"({{"sec":{},"nsec":{}}})"), ns / 1000000000u,
                 ns % 1000000000u);
}
void put_color(Buf& b, double r, double g, double bl, double a) {
  fmt::format_to(fmt::appender(b), FMT_COMPILE(R"({{"r":{},"g":{},"b":{},"a":{}}})"), r, g, bl, a);
}
void put_pose(Buf& b, const Vec3& p, const Quat& q) {
  fmt::format_to(fmt::appender(b), R"({{"position":)");
  put_vec(b, p);
  fmt::format_to(fmt::appender(b), R"(,"orientation":)");
  put_quat(b, q);
  b.push_back('}');
}
void put(Buf& b, std::string_view s) {
  b.append(s.data(), s.data() + s.size());
}

void cdr_header(cdr::Writer& w, std::uint64_t ns, std::string_view frame) {
  w.i32(static_cast<std::int32_t>(ns / 1000000000u));
  w.u32(static_cast<std::uint32_t>(ns % 1000000000u));
  w.str(frame);
}
void cdr_vec(cdr::Writer& w, const Vec3& v) {
  w.f64(v.x());
  w.f64(v.y());
  w.f64(v.z());
}
void cdr_pose(cdr::Writer& w, const Vec3& p, const Quat& q) {
  cdr_vec(w, p);
  w.f64(q.x());
  w.f64(q.y());
  w.f64(q.z());
  w.f64(q.w());
}

// A shape in a scene entity: {"pose":...,"size":...,"color":...} (+ cylinder scales).
std::string shape(const Vec3& p, const Quat& q, const Vec3& size, const std::array<double, 4>& c,
                  bool cylinder = false) {
  Buf b;
  put(b, R"({"pose":)");
  put_pose(b, p, q);
  put(b, R"(,"size":)");
  put_vec(b, size);
  put(b, R"(,"color":)");
  put_color(b, c[0], c[1], c[2], c[3]);
  if (cylinder) put(b, R"(,"bottom_scale":1,"top_scale":1)");
  b.push_back('}');
  return fmt::to_string(b);
}

std::string line_shape(int type, const std::vector<Vec3>& pts, double thickness,
                       const std::array<double, 4>& c) {
  Buf b;
  fmt::format_to(fmt::appender(b), R"({{"type":{},"pose":)", type);
  put_pose(b, Vec3::Zero(), Quat::Identity());
  fmt::format_to(fmt::appender(b), R"(,"thickness":{},"scale_invariant":false,"points":[)",
                 thickness);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (i) b.push_back(',');
    put_vec(b, pts[i]);
  }
  put(b, R"(],"color":)");
  put_color(b, c[0], c[1], c[2], c[3]);
  put(b, R"(,"colors":[],"indices":[]})");
  return fmt::to_string(b);
}

struct Shapes {
  std::vector<std::string> cubes, spheres, cylinders, lines;
};

std::string entity(std::uint64_t ns, const std::string& frame, const std::string& id,
                   bool frame_locked, const Shapes& s,
                   const std::vector<std::pair<std::string, std::string>>& metadata = {}) {
  Buf b;
  put(b, R"({"timestamp":)");
  put_time(b, ns);
  fmt::format_to(fmt::appender(b), R"(,"frame_id":{},"id":{},"lifetime":)", json(frame).dump(),
                 json(id).dump());
  put_time(b, 0);
  fmt::format_to(fmt::appender(b), R"(,"frame_locked":{},"metadata":[)", frame_locked);
  for (std::size_t i = 0; i < metadata.size(); ++i) {
    if (i) b.push_back(',');
    fmt::format_to(fmt::appender(b), R"({{"key":{},"value":{}}})", json(metadata[i].first).dump(),
                   json(metadata[i].second).dump());
  }
  b.push_back(']');
  const auto list = [&b](const char* name, const std::vector<std::string>& items) {
    fmt::format_to(fmt::appender(b), R"(,"{}":[)", name);
    for (std::size_t i = 0; i < items.size(); ++i) {
      if (i) b.push_back(',');
      put(b, items[i]);
    }
    b.push_back(']');
  };
  put(b, R"(,"arrows":[])");
  list("cubes", s.cubes);
  list("spheres", s.spheres);
  list("cylinders", s.cylinders);
  list("lines", s.lines);
  put(b, R"(,"triangles":[],"texts":[],"models":[]})");
  return fmt::to_string(b);
}

// The tension colour: blue when slack, green at t_ref, red at twice t_ref or more.
std::array<double, 4> tension_color(double t, double t_ref) {
  const double f = std::clamp(t / (2 * t_ref), 0.0, 1.0);
  const double r = std::clamp(2 * f - 1, 0.0, 1.0), bl = std::clamp(1 - 2 * f, 0.0, 1.0);
  return {r, 1 - r - bl, bl, 1.0};
}

double number_or(const json& j, const char* key, double dflt) {
  return j.is_object() && j.contains(key) && j[key].is_number() ? j[key].get<double>() : dflt;
}

std::optional<Vec3> vec_of(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_array() || j[key].size() != 3)
    return std::nullopt;
  Vec3 v;
  for (int i = 0; i < 3; ++i) {
    if (!j[key][static_cast<std::size_t>(i)].is_number()) return std::nullopt;
    v[i] = j[key][static_cast<std::size_t>(i)].get<double>();
  }
  return v;
}

// The static scene: bodies drawn in their own frames, and the Ch. 8 runway in the map frame.
std::string static_scene(std::uint64_t ns, const std::vector<Body>& bodies, const json& summary) {
  std::vector<std::string> ents;
  const std::array<double, 4> grey{0.25, 0.27, 0.3, 1}, rotor{0.6, 0.65, 0.7, 0.8},
      load{0.85, 0.45, 0.1, 1}, fw{0.9, 0.9, 0.92, 1}, net{0.2, 0.5, 0.9, 0.25};
  const Quat I = Quat::Identity();
  for (const Body& b : bodies) {
    Shapes s;
    if (b.multirotor) {
      // A 0.5 m frame: a flat body and four rotor discs.
      s.cubes.push_back(shape(Vec3::Zero(), I, {0.3, 0.3, 0.08}, grey));
      for (const double x : {-0.25, 0.25})
        for (const double y : {-0.25, 0.25})
          s.cylinders.push_back(shape({x, y, 0.06}, I, {0.25, 0.25, 0.02}, rotor, true));
    } else if (b.name == "load") {
      s.spheres.push_back(shape(Vec3::Zero(), I, {0.3, 0.3, 0.3}, load));
    } else if (b.name == "fw") {
      // A 2 m span fixed-wing: fuselage along x, wing along y (FLU).
      s.cubes.push_back(shape(Vec3::Zero(), I, {1.2, 0.14, 0.14}, fw));
      s.cubes.push_back(shape({0.05, 0, 0.02}, I, {0.3, 2.0, 0.03}, fw));
      s.cubes.push_back(shape({-0.55, 0, 0.12}, I, {0.15, 0.02, 0.25}, grey));
    } else if (b.name == "net") {
      // The net: width along body y, height along body z, normal body x (centred on net.p).
      const json& n = summary.contains("net") ? summary["net"] : json::object();
      const double w = number_or(n, "width_m", 5), h = number_or(n, "height_m", 3);
      s.cubes.push_back(shape(Vec3::Zero(), I, {0.01, w, h}, net));
      s.lines.push_back(line_shape(
          1, {{0, w / 2, h / 2}, {0, -w / 2, h / 2}, {0, -w / 2, -h / 2}, {0, w / 2, -h / 2}}, 0.04,
          {0.1, 0.3, 0.7, 1}));
    }
    ents.push_back(entity(ns, b.name, b.name, true, s));
  }
  // Ch. 8: the runway strip on the ground, its centre line, the fence and the recovery point.
  if (summary.contains("runway") && summary["runway"].is_object()) {
    const json& r = summary["runway"];
    const std::optional<Vec3> origin = vec_of(r, "origin");
    if (origin) {
      const double h = number_or(r, "heading_deg", 0) * M_PI / 180;
      const std::optional<Vec3> rp = vec_of(r, "recovery_point");
      double L = number_or(r, "length_m", 0);
      const Vec3 along_ned(std::cos(h), std::sin(h), 0);
      if (!(L > 0)) L = rp ? std::max(1.0, 1.5 * (*rp - *origin).dot(along_ned)) : 100;
      const json& fence = r.contains("fence") ? r["fence"] : json::object();
      const double fw_ = number_or(fence, "width_m", 0), fh = number_or(fence, "height_m", 0);
      // Heading h from north (NED yaw) is a yaw of pi/2 - h about ENU z.
      const Quat yaw(Eigen::AngleAxisd(M_PI / 2 - h, Vec3::UnitZ()));
      const Vec3 o = ros::ned_to_enu(*origin);
      const Vec3 mid = ros::ned_to_enu(*origin + along_ned * (L / 2));
      Shapes s;
      s.cubes.push_back(shape({mid.x(), mid.y(), 0.01}, yaw, {L, fw_ > 0 ? fw_ : 5, 0.02},
                              {0.54, 0.58, 0.61, 0.5}));
      s.lines.push_back(
          line_shape(0, {o, ros::ned_to_enu(*origin + along_ned * L)}, 0.05, {0.3, 0.3, 0.3, 1}));
      if (fw_ > 0 && fh > 0)
        s.cubes.push_back(shape(mid, yaw, {L, fw_, fh}, {0.88, 0.69, 0, 0.12}));
      if (rp)
        s.spheres.push_back(shape(ros::ned_to_enu(*rp), I, {0.5, 0.5, 0.5}, {0.1, 0.7, 0.2, 1}));
      ents.push_back(entity(ns, "map", "runway", false, s));
    }
  }
  std::string out = R"({"deletions":[],"entities":[)";
  for (std::size_t i = 0; i < ents.size(); ++i) out += (i ? "," : "") + ents[i];
  return out + "]}";
}

}  // namespace

struct McapRunWriter::Impl {
  std::vector<std::string> names;
  std::map<std::string, int> index;
  std::size_t width = 0;
  AtomicFile file;
  mcap::WriterOptions wo;
  mcap::Writer w;
  std::vector<Body> bodies;
  std::vector<Cable> cables;
  std::vector<LogChannel> logs;
  std::uint16_t tf_ch = 0, scene_ch = 0, static_ch = 0, events_ch = 0, events_log_ch = 0;
  double t_ref = 0;  // N: the cable colour scale's green
  // Encoding scratch, reused row after row.
  std::vector<std::uint8_t> cdr_buf;
  Buf b;
  std::vector<Quat> q_enu;
  std::vector<Vec3> p_enu;
  std::uint64_t first_ns = 0;
  std::size_t rows = 0;
  // The writer thread and its queue of row blocks.
  bool threaded = false;
  std::thread worker;
  std::mutex mu;
  std::condition_variable ready, space;
  std::deque<std::vector<double>> queue;
  std::vector<double> block;
  bool closing = false;
  std::exception_ptr error;         // the first failure (read after the worker has ended)
  std::atomic<bool> failed{false};  // the same, for the producer while the worker runs
  static constexpr std::size_t kBlockRows = 64, kMaxBlocks = 256;

  Impl(const std::vector<std::string>& cols, const json& description, const fs::path& out,
       const McapOptions& opt)
      : names(cols),
        file(out),
        wo(writer_options(opt)),
        w([this](const std::uint8_t* d, std::size_t n) { file.write(d, n); }, wo) {
    width = names.size();
    if (width == 0 || names[0] != "t")
      throw std::invalid_argument("the log's first column is not t");
    for (std::size_t i = 0; i < width; ++i) index[names[i]] = static_cast<int>(i);
    layout();
    t_ref = reference_tension(description, cables.size());
    q_enu.resize(bodies.size());
    p_enu.resize(bodies.size());
    cdr_buf.reserve(1024);
  }
  ~Impl() { stop(); }

  static mcap::WriterOptions writer_options(const McapOptions& opt) {
    mcap::WriterOptions o;
    o.compression = opt.compression;
    o.zstd_level = 1;
    o.profile = "ros2";
    o.library = std::string("slung ") + SLUNG_VERSION;
    return o;
  }

  int find(const std::string& n) const {
    const auto it = index.find(n);
    return it == index.end() ? -1 : it->second;
  }
  // The first of three consecutive columns N.x, N.y, N.z (or N.roll|pitch|yaw), or -1.
  int vec(const std::string& n, const char* a = "x", const char* b2 = "y",
          const char* c = "z") const {
    const int i = find(n + "." + a);
    if (i < 0 || find(n + "." + b2) != i + 1 || find(n + "." + c) != i + 2) return -1;
    return i;
  }

  // The green of the cable colours: the static share of the suspended weight per cable,
  // g * (mass of the bodies that are neither multirotors nor the fixed-wing) / cables.
  static double reference_tension(const json& d, std::size_t n_cables) {
    double m = 0;
    if (d.contains("bodies") && d["bodies"].is_object())
      for (const auto& [name, body] : d["bodies"].items()) {
        const std::string kind = body.contains("kind") && body["kind"].is_string()
                                     ? body["kind"].get<std::string>()
                                     : "";
        if (kind != "multirotor" && kind != "fixed_wing") m += number_or(body, "mass_kg", 0);
      }
    return n_cables > 0 && m > 0 ? 9.81 * m / static_cast<double>(n_cables) : 10.0;
  }

  // Which columns make which message; the schemas and channels.
  void layout() {
    std::vector<std::string> entities;
    for (const std::string& n : names) {
      if (n == "t") continue;
      const std::size_t dot = n.find('.');
      const std::string e = dot == std::string::npos ? "run" : n.substr(0, dot);
      if (std::find(entities.begin(), entities.end(), e) == entities.end()) entities.push_back(e);
    }
    // "uav" or "cable" followed by one or more digits.
    const auto numbered = [](const std::string& e, std::string_view prefix) {
      return e.size() > prefix.size() && e.compare(0, prefix.size(), prefix) == 0 &&
             std::all_of(e.begin() + static_cast<std::ptrdiff_t>(prefix.size()), e.end(),
                         [](char c) { return c >= '0' && c <= '9'; });
    };
    for (const std::string& e : entities) {
      if (numbered(e, "cable")) {
        Cable c{e, find(e + ".tension"), vec(e + ".a"), vec(e + ".b")};
        if (c.tension >= 0 && c.a >= 0 && c.b >= 0) cables.push_back(c);
        continue;
      }
      const bool uav = numbered(e, "uav");
      if (!uav && e != "load" && e != "fw" && e != "net") continue;
      Body bd;
      bd.name = e;
      bd.multirotor = uav;
      bd.topic = e == "fw" ? "/fixed_wing" : "/" + e;
      bd.p = vec(e + ".p");
      if (bd.p < 0) continue;
      bd.v = vec(e + ".v");
      bd.att = vec(e + ".att", "roll", "pitch", "yaw");
      bd.omega = vec(e + ".omega");
      bd.cmd = vec(e + ".cmd.F");
      bd.thrust = vec(e + ".thrust");
      bodies.push_back(bd);
    }
    const std::uint16_t s_pose =
        w.add_schema("geometry_msgs/msg/PoseStamped", "ros2msg", pose_stamped_def());
    std::uint16_t s_odom = 0, s_setpoint = 0, s_wrench = 0;
    for (Body& bd : bodies) {
      bd.pose_ch = w.add_channel(s_pose, bd.topic + "/pose", "cdr");
      if (!bd.multirotor) continue;
      if (bd.v >= 0) {
        if (!s_odom) s_odom = w.add_schema("nav_msgs/msg/Odometry", "ros2msg", odometry_def());
        bd.odom_ch = w.add_channel(s_odom, bd.topic + "/odom", "cdr");
      }
      if (bd.cmd >= 0 && bd.thrust >= 0) {
        if (!s_setpoint)
          s_setpoint = w.add_schema("slung_msgs/msg/Setpoint", "ros2msg", setpoint_def());
        bd.setpoint_ch = w.add_channel(s_setpoint, bd.topic + "/setpoint", "cdr");
      }
    }
    for (Cable& c : cables) {
      if (!s_wrench)
        s_wrench = w.add_schema("geometry_msgs/msg/WrenchStamped", "ros2msg", wrench_stamped_def());
      c.wrench_ch = w.add_channel(s_wrench, "/" + c.name + "/wrench", "cdr");
    }
    tf_ch = w.add_channel(
        w.add_schema("foxglove.FrameTransforms", "jsonschema", frame_transforms_schema().dump()),
        "/tf", "json");
    const std::uint16_t s_scene =
        w.add_schema("foxglove.SceneUpdate", "jsonschema", scene_update_schema().dump());
    scene_ch = w.add_channel(s_scene, "/scene", "json");
    static_ch = w.add_channel(s_scene, "/scene/static", "json");
    events_ch = w.add_channel(w.add_schema("slung.Event", "jsonschema", event_schema().dump()),
                              "/events", "json");
    events_log_ch = w.add_channel(w.add_schema("foxglove.Log", "jsonschema", log_schema().dump()),
                                  "/events/log", "json");
    // /log/ENTITY: every column but t in exactly one channel.
    for (const std::string& e : entities) {
      Node root;
      for (std::size_t i = 1; i < width; ++i) {
        const std::string& n = names[i];
        const std::size_t dot = n.find('.');
        if (dot == std::string::npos ? e == "run" : (dot == e.size() && n.compare(0, dot, e) == 0))
          insert(root, dot == std::string::npos ? n : n.substr(dot + 1), static_cast<int>(i));
      }
      LogChannel lc;
      lc.entity = e;
      lc.text.push_back(R"({"t":)");
      lc.cols.push_back(0);
      std::string pending;
      emit_fields(root, lc, pending, true);
      lc.text.push_back(pending + "}");
      json schema = tree_schema(root, names);
      schema["properties"]["t"] = num();
      schema["title"] = "slung.log." + e;
      schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
      lc.ch = w.add_channel(w.add_schema("slung.log." + e, "jsonschema", schema.dump()),
                            "/log/" + e, "json", {{"entity", e}});
      logs.push_back(std::move(lc));
    }
  }

  void send_json(std::uint16_t ch, std::uint64_t ns) {
    w.write_message(ch, ns, std::string_view(b.data(), b.size()));
  }
  void send_cdr(std::uint16_t ch, std::uint64_t ns) {
    w.write_message(ch, ns, ns, cdr_buf.data(), cdr_buf.size());
  }

  // The messages of one log row, in channel order.
  void encode(const double* row) {
    const auto v3 = [row](int c) { return Vec3(row[c], row[c + 1], row[c + 2]); };
    const std::uint64_t ns = to_ns(row[0]);
    if (rows++ == 0) first_ns = ns;
    for (std::size_t k = 0; k < bodies.size(); ++k) {
      const Body& bd = bodies[k];
      // A body with no attitude (a point-mass load) gets the identity quaternion.
      Mat3 R = Mat3::Identity();
      if (bd.att >= 0) R = rotation_zyx(row[bd.att], row[bd.att + 1], row[bd.att + 2]);
      p_enu[k] = ros::ned_to_enu(v3(bd.p));
      q_enu[k] = bd.att >= 0 ? ros::attitude_to_enu_flu(R) : Quat::Identity();
      {
        cdr::Writer cw(cdr_buf);
        cdr_header(cw, ns, "map");
        cdr_pose(cw, p_enu[k], q_enu[k]);
        send_cdr(bd.pose_ch, ns);
      }
      if (bd.odom_ch) {
        cdr::Writer cw(cdr_buf);
        cdr_header(cw, ns, "map");
        cw.str(bd.name);
        cdr_pose(cw, p_enu[k], q_enu[k]);
        for (int i = 0; i < 36; ++i) cw.f64(0);
        // Twist in the child (body) frame, REP 105.
        cdr_vec(cw, ros::frd_to_flu(R.transpose() * v3(bd.v)));
        cdr_vec(cw, bd.omega >= 0 ? ros::frd_to_flu(v3(bd.omega)) : Vec3::Zero());
        for (int i = 0; i < 36; ++i) cw.f64(0);
        send_cdr(bd.odom_ch, ns);
      }
      if (bd.setpoint_ch) {
        const Vec3 F = v3(bd.cmd);
        cdr::Writer cw(cdr_buf);
        cdr_header(cw, ns, "map");
        cdr_vec(cw, ros::ned_to_enu(F));
        cw.f64(F.norm());
        cdr_vec(cw, ros::ned_to_enu(v3(bd.thrust)));
        send_cdr(bd.setpoint_ch, ns);
      }
    }
    // Cable wrenches: the force on the first body, tension along a -> b.
    for (const Cable& c : cables) {
      const Vec3 d = v3(c.b) - v3(c.a);
      const double len = d.norm();
      const Vec3 f = len > 0 ? Vec3(row[c.tension] * d / len) : Vec3::Zero();
      cdr::Writer cw(cdr_buf);
      cdr_header(cw, ns, "map");
      cdr_vec(cw, ros::ned_to_enu(f));
      cdr_vec(cw, Vec3::Zero());
      send_cdr(c.wrench_ch, ns);
    }
    // /tf: map -> every body.
    b.clear();
    put(b, R"({"transforms":[)");
    for (std::size_t k = 0; k < bodies.size(); ++k) {
      if (k) b.push_back(',');
      put(b, R"({"timestamp":)");
      put_time(b, ns);
      put(b, R"(,"parent_frame_id":"map","child_frame_id":")");
      put(b, bodies[k].name);
      put(b, R"(","translation":)");
      put_vec(b, p_enu[k]);
      put(b, R"(,"rotation":)");
      put_quat(b, q_enu[k]);
      b.push_back('}');
    }
    put(b, "]}");
    send_json(tf_ch, ns);
    // /scene: the cables, coloured by tension.
    Shapes lines;
    std::vector<std::pair<std::string, std::string>> tensions;
    for (const Cable& c : cables) {
      const double T = row[c.tension];
      lines.lines.push_back(line_shape(0, {ros::ned_to_enu(v3(c.a)), ros::ned_to_enu(v3(c.b))},
                                       0.03, tension_color(T, t_ref)));
      tensions.emplace_back(c.name + ".tension", fmt::format(FMT_COMPILE("{}"), T));
    }
    b.clear();
    put(b, R"({"deletions":[],"entities":[)");
    put(b, entity(ns, "map", "cables", false, lines, tensions));
    put(b, "]}");
    send_json(scene_ch, ns);
    // /log/ENTITY.
    for (const LogChannel& lc : logs) {
      b.clear();
      for (std::size_t i = 0; i < lc.cols.size(); ++i) {
        put(b, lc.text[i]);
        put_num(b, row[lc.cols[i]]);
      }
      put(b, lc.text.back());
      send_json(lc.ch, ns);
    }
  }

  // The writer thread; when no thread can be made, the rows are written inline instead.
  void start_worker() {
    threaded = true;
    try {
      worker = std::thread([this] { run_worker(); });
    } catch (const std::system_error&) {
      threaded = false;
    }
  }
  void run_worker() {
    std::unique_lock<std::mutex> lock(mu);
    while (true) {
      ready.wait(lock, [this] { return closing || !queue.empty(); });
      if (queue.empty()) return;  // closing, and everything written
      std::vector<double> blk = std::move(queue.front());
      queue.pop_front();
      space.notify_one();
      lock.unlock();
      try {
        if (!error)
          for (std::size_t r = 0; r + width <= blk.size(); r += width) encode(blk.data() + r);
      } catch (...) {
        error = std::current_exception();
        failed = true;
      }
      lock.lock();
    }
  }
  void hand_over() {
    if (block.empty()) return;
    if (!threaded) {
      try {
        for (std::size_t r = 0; r + width <= block.size(); r += width) encode(block.data() + r);
      } catch (...) {
        error = std::current_exception();
        failed = true;
      }
      block.clear();
      return;
    }
    std::unique_lock<std::mutex> lock(mu);
    space.wait(lock, [this] { return queue.size() < kMaxBlocks; });
    queue.push_back(std::move(block));
    block = {};
    ready.notify_one();
  }
  void add_row(const double* row) {
    if (failed) return;  // a write failed: finish() reports it
    if (block.capacity() == 0) block.reserve(kBlockRows * width);
    block.insert(block.end(), row, row + width);
    if (block.size() >= kBlockRows * width) hand_over();
  }
  // Waits for the writer thread to write everything handed over, and ends it.
  void stop() {
    if (!worker.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mu);
      closing = true;
    }
    ready.notify_one();
    worker.join();
  }

  McapStats finish(const json& summary, const std::string& summary_text, const std::string& yaml) {
    hand_over();
    stop();
    if (error) std::rethrow_exception(error);
    if (rows == 0) throw std::invalid_argument("the log has no rows");
    // The static scene at the first row's time.
    b.clear();
    put(b, static_scene(first_ns, bodies, summary));
    send_json(static_ch, first_ns);
    // Events, as summary.json lists them, at their times.
    const json& events = summary.contains("events") && summary["events"].is_array()
                             ? summary["events"]
                             : json::array();
    const auto text = [](const json& e, const char* k) {
      return e.contains(k) && e[k].is_string() ? e[k].get<std::string>() : std::string();
    };
    for (const json& e : events) {
      const std::uint64_t ens = to_ns(number_or(e, "t", 0));
      b.clear();
      put(b, e.dump(-1, ' ', false, json::error_handler_t::replace));
      send_json(events_ch, ens);
      const std::string kind = text(e, "kind");
      const int level = kind == "abort" || kind == "fault" || kind == "miss" ? 3 : 2;
      b.clear();
      put(b, R"({"timestamp":)");
      put_time(b, ens);
      fmt::format_to(fmt::appender(b), R"(,"level":{},"message":{},"name":{},"file":"","line":0}})",
                     level,
                     json(text(e, "what")).dump(-1, ' ', false, json::error_handler_t::replace),
                     json(kind).dump(-1, ' ', false, json::error_handler_t::replace));
      send_json(events_log_ch, ens);
    }
    w.add_attachment("summary.json", "application/json", summary_text);
    if (!yaml.empty()) w.add_attachment("scenario.yaml", "application/yaml", yaml);
    const auto meta = [&](const char* k) -> std::string {
      if (!summary.contains(k)) return "";
      const json& v = summary[k];
      return v.is_string() ? v.get<std::string>() : v.dump();
    };
    w.add_metadata("slung", {{"scenario", meta("scenario")},
                             {"family", meta("family")},
                             {"seed", meta("seed")},
                             {"status", meta("status")},
                             {"duration_s", meta("duration_s")},
                             {"library", wo.library}});
    w.finish();
    file.commit();
    McapStats st;
    st.bytes = w.bytes_written();
    st.messages = w.message_count();
    st.channels = static_cast<int>(w.channel_count());
    return st;
  }
};

McapRunWriter::McapRunWriter(const std::vector<std::string>& columns, const json& description,
                             const fs::path& out_file, const McapOptions& opt, bool threaded)
    : impl_(std::make_unique<Impl>(columns, description, out_file, opt)) {
  if (threaded) impl_->start_worker();
}
McapRunWriter::~McapRunWriter() = default;
void McapRunWriter::add_row(const double* row) {
  impl_->add_row(row);
}
McapStats McapRunWriter::finish(const json& summary, const std::string& summary_text,
                                const std::string& scenario_yaml) {
  return impl_->finish(summary, summary_text, scenario_yaml);
}

McapStats write_run_mcap(const Series& log, const json& summary, const std::string& summary_text,
                         const std::string& scenario_yaml, const fs::path& out_file,
                         const McapOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  McapRunWriter w(log.names, summary, out_file, opt, false);
  std::vector<double> row(log.names.size());
  for (std::size_t r = 0; r < log.rows(); ++r) {
    for (std::size_t i = 0; i < row.size(); ++i) row[i] = log.cols[i][r];
    w.add_row(row.data());
  }
  McapStats st = w.finish(summary, summary_text, scenario_yaml);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

McapStats convert_run_to_mcap(const fs::path& dir, const fs::path& out_file,
                              const McapOptions& opt) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw RunFolderError(
        fmt::format("{}: not a folder (a run folder holds log.csv, summary.json "
                    "and scenario.yaml)",
                    dir.string()));
  for (const char* f : {"log.csv", "summary.json"})
    if (!fs::is_regular_file(dir / f, ec))
      throw RunFolderError(fmt::format("{}: no {} (is this a slung run folder?)", dir.string(), f));
  std::string summary_text, yaml;
  json summary;
  LogTable table;
  try {
    summary_text = read_file_text(dir / "summary.json");
    if (fs::is_regular_file(dir / "scenario.yaml", ec))
      yaml = read_file_text(dir / "scenario.yaml");
    table = read_log_csv(dir / "log.csv");
  } catch (const LogReadError& e) {
    throw RunFolderError(e.what());
  }
  try {
    summary = json::parse(summary_text);
  } catch (const json::exception& e) {
    throw RunFolderError(
        fmt::format("{}: not valid JSON ({})", (dir / "summary.json").string(), e.what()));
  }
  if (!summary.is_object())
    throw RunFolderError(fmt::format("{}: not a JSON object", (dir / "summary.json").string()));
  if (table.columns.empty() || table.columns.front() != "t")
    throw RunFolderError(fmt::format("{}: the first column must be t", (dir / "log.csv").string()));
  if (table.rows_total == 0)
    throw RunFolderError(fmt::format("{}: no rows", (dir / "log.csv").string()));
  // A log cut at a line boundary still parses: its last time must be the time the run reached.
  const double t_end = table.data[0].back();
  if (summary.contains("duration_s") && summary["duration_s"].is_number()) {
    const double d = summary["duration_s"].get<double>();
    if (std::abs(t_end - d) > 1e-9 * std::max(1.0, std::abs(d)))
      throw RunFolderError(fmt::format(
          "{}: the log ends at t = {} s but summary.json says the run reached {} s (a truncated "
          "log.csv?)",
          (dir / "log.csv").string(), t_end, d));
  }
  Series s;
  s.names = std::move(table.columns);
  s.cols = std::move(table.data);
  return write_run_mcap(s, summary, summary_text, yaml, out_file, opt);
}

}  // namespace slung::io
