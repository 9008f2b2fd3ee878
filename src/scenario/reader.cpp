#include "slung/scenario/reader.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

namespace slung::scenario {

namespace {
// Shortest text that reads back as the same double.
std::string shortest(double v) {
  return fmt::format("{}", v);
}
}  // namespace

Check positive() {
  return [](double v) { return v > 0 ? std::string() : fmt::format("must be > 0 (got {})", v); };
}
Check non_negative() {
  return [](double v) { return v >= 0 ? std::string() : fmt::format("must be >= 0 (got {})", v); };
}
Check in_range(double lo, double hi) {
  return [lo, hi](double v) {
    return (v >= lo && v <= hi) ? std::string()
                                : fmt::format("must be in [{}, {}] (got {})", lo, hi, v);
  };
}

Section::Section(YAML::Node node, std::string path, std::shared_ptr<const Source> src,
                 YAML::Node out, int key_line)
    : node_(std::move(node)),
      path_(std::move(path)),
      src_(std::move(src)),
      out_(std::move(out)),
      key_line_(key_line) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    fail("", "must be a mapping of keys to values");
}

std::string Section::key_path(const std::string& key) const {
  if (key.empty()) return path_;
  return path_.empty() ? key : path_ + "." + key;
}

bool Section::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YAML::Node Section::value(const std::string& key) const {
  if (!node_.IsMap()) return YAML::Node();
  return node_[key];
}

int Section::line_of(const std::string& key) const {
  if (node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.Scalar() == key) return it->first.Mark().line + 1;
  }
  return key_line_;
}

void Section::fail(const std::string& key, const std::string& msg) const {
  const std::string kp = key_path(key);
  // Keys set on the command line are reported there, not at a line of the file.
  for (const std::string& o : src_->overrides) {
    if (kp == o || kp.rfind(o + ".", 0) == 0 || o.rfind(kp + ".", 0) == 0)
      throw ScenarioError(fmt::format("{}: --set {}: key '{}': {}", src_->file, o, kp, msg));
  }
  throw ScenarioError(fmt::format("{}:{}: key '{}': {}", src_->file, line_of(key), kp, msg));
}

double Section::parse_number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "must be a number");
  const std::string& s = n.Scalar();
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, fmt::format("must be a number (got '{}')", s));
  }
  if (!std::isfinite(v)) fail(key, fmt::format("must be a finite number (got '{}')", s));
  return v;
}

double Section::number(const std::string& key, double def, const Check& check) {
  known_.insert(key);
  const YAML::Node n = value(key);
  const double v = (n.IsDefined() && !n.IsNull()) ? parse_number(n, key) : def;
  if (check) {
    const std::string e = check(v);
    if (!e.empty()) fail(key, e);
  }
  out_[key] = shortest(v);
  return v;
}

double Section::required_number(const std::string& key, const Check& check) {
  if (!has(key)) {
    known_.insert(key);
    fail(key, "is required");
  }
  return number(key, 0.0, check);
}

long Section::integer(const std::string& key, long def, long lo, long hi) {
  const double v = number(key, static_cast<double>(def),
                          in_range(static_cast<double>(lo), static_cast<double>(hi)));
  if (v != std::floor(v)) fail(key, fmt::format("must be a whole number (got {})", v));
  out_[key] = static_cast<long>(v);
  return static_cast<long>(v);
}

bool Section::boolean(const std::string& key, bool def) {
  known_.insert(key);
  const YAML::Node n = value(key);
  bool v = def;
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsScalar()) fail(key, "must be true or false");
    try {
      v = n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, fmt::format("must be true or false (got '{}')", n.Scalar()));
    }
  }
  out_[key] = v;
  return v;
}

std::string Section::text(const std::string& key, const std::string& def) {
  known_.insert(key);
  const YAML::Node n = value(key);
  std::string v = def;
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsScalar()) fail(key, "must be a string");
    v = n.Scalar();
  }
  out_[key] = v;
  return v;
}

std::string Section::choice(const std::string& key, const std::string& def,
                            const std::vector<std::string>& options) {
  const std::string v = text(key, def);
  for (const std::string& o : options)
    if (o == v) return v;
  std::string list;
  for (const std::string& o : options) list += (list.empty() ? "" : ", ") + o;
  fail(key, fmt::format("must be one of {} (got '{}')", list, v));
}

Eigen::VectorXd Section::vector(const std::string& key, const Eigen::VectorXd& def,
                                Eigen::Index size, const Check& check) {
  known_.insert(key);
  const YAML::Node n = value(key);
  Eigen::VectorXd v = def;
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsSequence() || static_cast<Eigen::Index>(n.size()) != size)
      fail(key, fmt::format("must be a list of {} numbers", size));
    for (Eigen::Index i = 0; i < size; ++i)
      v(i) = parse_number(n[static_cast<std::size_t>(i)], key);
  }
  YAML::Node seq(YAML::NodeType::Sequence);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  for (Eigen::Index i = 0; i < size; ++i) {
    if (check) {
      const std::string e = check(v(i));
      if (!e.empty()) fail(key, e);
    }
    seq.push_back(shortest(v(i)));
  }
  out_[key] = seq;
  return v;
}

std::vector<std::vector<long>> Section::integer_lists(const std::string& key, long lo, long hi) {
  known_.insert(key);
  const YAML::Node n = value(key);
  std::vector<std::vector<long>> out;
  if (!n.IsDefined() || n.IsNull()) return out;
  if (!n.IsSequence()) fail(key, "must be a list of lists of whole numbers");
  YAML::Node seq(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node row = n[i];
    if (!row.IsSequence())
      fail(key, fmt::format("item {} must be a list of whole numbers (got '{}')", i + 1,
                            row.IsScalar() ? row.Scalar() : std::string("a mapping")));
    std::vector<long> r;
    YAML::Node rs(YAML::NodeType::Sequence);
    rs.SetStyle(YAML::EmitterStyle::Flow);
    for (std::size_t j = 0; j < row.size(); ++j) {
      const double v = parse_number(row[j], key);
      if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
        fail(key, fmt::format("item {}: {} is not a whole number in [{}, {}]", i + 1, v, lo, hi));
      r.push_back(static_cast<long>(v));
      rs.push_back(static_cast<long>(v));
    }
    seq.push_back(rs);
    out.push_back(r);
  }
  out_[key] = seq;
  return out;
}

Eigen::Vector3d Section::vec3(const std::string& key, const Eigen::Vector3d& def,
                              const Check& check) {
  return vector(key, def, 3, check);
}

Section Section::child(const std::string& key) {
  known_.insert(key);
  YAML::Node n = value(key);
  if (n.IsDefined() && !n.IsNull() && !n.IsMap()) fail(key, "must be a mapping of keys to values");
  out_[key] = YAML::Node(YAML::NodeType::Map);
  return Section(n.IsDefined() ? n : YAML::Node(), key_path(key), src_, out_[key], line_of(key));
}

std::vector<Section> Section::list(const std::string& key) {
  known_.insert(key);
  YAML::Node n = value(key);
  std::vector<Section> items;
  YAML::Node seq(YAML::NodeType::Sequence);
  seq.SetStyle(YAML::EmitterStyle::Flow);
  if (n.IsDefined() && !n.IsNull()) {
    if (!n.IsSequence()) fail(key, "must be a list");
    if (n.size() > 0) seq.SetStyle(YAML::EmitterStyle::Block);
    for (std::size_t i = 0; i < n.size(); ++i) {
      YAML::Node o(YAML::NodeType::Map);
      seq.push_back(o);
    }
    out_[key] = seq;
    for (std::size_t i = 0; i < n.size(); ++i)
      items.emplace_back(n[i], fmt::format("{}[{}]", key_path(key), i), src_, out_[key][i],
                         n[i].Mark().line + 1);
  } else {
    out_[key] = seq;
  }
  return items;
}

void Section::finish() const {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (known_.count(k)) continue;
    std::string best;
    std::size_t best_d = 1000;
    for (const std::string& c : known_) {
      const std::size_t d = edit_distance(k, c);
      if (d < best_d) best_d = d, best = c;
    }
    std::string msg = "unknown key";
    if (!best.empty() && best_d <= std::max<std::size_t>(2, k.size() / 3))
      msg += fmt::format(" (did you mean '{}'?)", key_path(best));
    else if (!known_.empty()) {
      std::string all;
      for (const std::string& c : known_) all += (all.empty() ? "" : ", ") + c;
      msg += " (valid keys here: " + all + ")";
    }
    fail(k, msg);
  }
}

YAML::Node load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ScenarioError(fmt::format("{}: cannot open the scenario file", file));
  try {
    return YAML::Load(in);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(fmt::format("{}:{}: invalid YAML: {}", file, e.mark.line + 1, e.msg));
  }
}

void apply_override(YAML::Node& root, const std::string& assignment, Source& src) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(fmt::format("--set {}: expected key=value", assignment));
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(fmt::format("--set {}: invalid value: {}", assignment, e.msg));
  }
  // Walk the dotted path, creating mappings as needed (unknown keys are caught by finish()).
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // A part may index a list: "uavs[1]" (0-based, as the error messages print it).
  const auto split = [&](const std::string& part, std::string& name) {
    const auto lb = part.find('[');
    name = part.substr(0, lb);
    if (lb == std::string::npos) return -1L;
    const auto rb = part.find(']', lb);
    const std::string idx = part.substr(lb + 1, rb == std::string::npos ? rb : rb - lb - 1);
    if (rb != part.size() - 1 || idx.empty() ||
        idx.find_first_not_of("0123456789") != std::string::npos)
      throw ScenarioError(fmt::format("--set {}: bad list index in '{}'", assignment, part));
    return std::stol(idx);
  };
  const auto element = [&](YAML::Node list, const std::string& name, long idx) {
    if (!list.IsSequence())
      throw ScenarioError(fmt::format("--set {}: '{}' is not a list", assignment, name));
    if (idx >= static_cast<long>(list.size()))
      throw ScenarioError(fmt::format("--set {}: '{}' has {} items (index {} given)", assignment,
                                      name, list.size(), idx));
    return list[static_cast<std::size_t>(idx)];
  };
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    std::string name;
    const long idx = split(parts[i], name);
    YAML::Node next = chain.back()[name];
    // (YAML::Node assignment writes through; reset() rebinds the handle.)
    if (idx >= 0) next.reset(element(next, name, idx));
    if (next.IsDefined() && !next.IsNull() && !next.IsMap())
      throw ScenarioError(fmt::format("--set {}: '{}' is not a mapping", assignment, parts[i]));
    if (!next.IsDefined() || next.IsNull()) {
      if (idx >= 0)
        throw ScenarioError(fmt::format("--set {}: '{}' is not a mapping", assignment, parts[i]));
      chain.back()[name] = YAML::Node(YAML::NodeType::Map);
      next.reset(chain.back()[name]);
    }
    chain.push_back(next);
  }
  std::string last;
  const long idx = split(parts.back(), last);
  if (idx >= 0) {
    YAML::Node list = chain.back()[last];
    element(list, last, idx) = value;
  } else {
    chain.back()[last] = value;
  }
  src.overrides.insert(key);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace slung::scenario
