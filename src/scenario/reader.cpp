#include "slung/scenario/reader.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>
#include <yaml-cpp/depthguard.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>

namespace slung::scenario {

namespace {

// Shortest text that reads back as the same double.
std::string shortest(double v) {
  return fmt::format("{}", v);
}

// Bytes of the valid UTF-8 sequence at s[i] (0 when it is not one: a stray byte, an overlong
// form, a surrogate or a code point above U+10FFFF); *cp its code point.
std::size_t utf8_at(const std::string& s, std::size_t i, unsigned* cp) {
  const auto c = static_cast<unsigned char>(s[i]);
  if (c < 0x80) return *cp = c, 1;
  std::size_t n = 0;
  unsigned v = 0;
  if ((c & 0xE0) == 0xC0)
    n = 2, v = c & 0x1Fu;
  else if ((c & 0xF0) == 0xE0)
    n = 3, v = c & 0x0Fu;
  else if ((c & 0xF8) == 0xF0)
    n = 4, v = c & 0x07u;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto cc = static_cast<unsigned char>(s[i + k]);
    if ((cc & 0xC0) != 0x80) return 0;
    v = (v << 6) | (cc & 0x3Fu);
  }
  static constexpr unsigned kMin[] = {0, 0, 0x80, 0x800, 0x10000};
  if (v < kMin[n] || (v >= 0xD800 && v <= 0xDFFF) || v > 0x10FFFF) return 0;
  *cp = v;
  return n;
}

// printable() and the number of characters of s (a byte that is not UTF-8 counts as one).
std::string escape(const std::string& s, std::size_t max_chars, std::size_t* count) {
  std::string out;
  std::size_t chars = 0;
  for (std::size_t i = 0; i < s.size(); ++chars) {
    unsigned cp = 0;
    const std::size_t n = utf8_at(s, i, &cp);
    if (chars == max_chars) out += "\u2026";  // cut: an ellipsis, then only counted
    if (chars < max_chars) {
      if (n == 0)
        out += fmt::format("\\x{:02x}", static_cast<unsigned char>(s[i]));
      else if (cp == '\n')
        out += "\\n";
      else if (cp == '\t')
        out += "\\t";
      else if (cp == '\r')
        out += "\\r";
      else if (cp < 0x20 || cp == 0x7F || (cp >= 0x80 && cp < 0xA0) || cp == 0x2028 || cp == 0x2029)
        out += fmt::format("\\u{:04x}", cp);
      else
        out.append(s, i, n);
    }
    i += n == 0 ? 1 : n;
  }
  *count = chars;
  return out;
}

// Whether path is key or a key below it ("wind.gusts[0].duration" is below "wind.gusts").
bool under(const std::string& path, const std::string& key) {
  if (path == key) return true;
  return path.size() > key.size() && path.compare(0, key.size(), key) == 0 &&
         (path[key.size()] == '.' || path[key.size()] == '[');
}

// One step of a dotted key path: a name and the list indices after it ("uavs[1]").
struct PathPart {
  std::string name;
  std::vector<std::size_t> index;
};

std::vector<PathPart> split_path(const std::string& path) {
  std::vector<PathPart> parts;
  std::size_t i = 0;
  while (i <= path.size()) {
    PathPart p;
    while (i < path.size() && path[i] != '.' && path[i] != '[') p.name += path[i++];
    while (i < path.size() && path[i] == '[') {
      std::size_t k = 0;
      const auto* b = path.data() + i + 1;
      const auto r = std::from_chars(b, path.data() + path.size(), k);
      p.index.push_back(r.ec == std::errc() ? k : static_cast<std::size_t>(-1));
      i = path.find(']', i);
      i = i == std::string::npos ? path.size() : i + 1;
    }
    parts.push_back(p);
    if (i >= path.size() || path[i] != '.') break;
    ++i;
  }
  return parts;
}

// The node at a key path of the document (undefined when absent) and the line of its key (of
// the deepest key of the path found in the file, 1 when none is).
YAML::Node find_path(const YAML::Node& root, const std::string& path, int* line) {
  *line = 1;
  YAML::Node n = root;
  for (const PathPart& p : split_path(path)) {
    if (!n.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    YAML::Node next(YAML::NodeType::Undefined);
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar() || it->first.Scalar() != p.name) continue;
      if (it->first.Mark().line >= 0) *line = it->first.Mark().line + 1;
      next.reset(it->second);
      break;
    }
    if (!next.IsDefined()) return next;
    for (const std::size_t k : p.index) {
      if (!next.IsSequence() || k >= next.size()) return YAML::Node(YAML::NodeType::Undefined);
      const YAML::Node item = next[k];
      if (item.Mark().line >= 0) *line = item.Mark().line + 1;
      next.reset(item);
    }
    n.reset(next);
  }
  return n;
}

}  // namespace

std::string printable(const std::string& s, std::size_t max_chars) {
  std::size_t count = 0;
  return escape(s, max_chars, &count);
}

std::string echo(const std::string& s, std::size_t max_chars) {
  std::size_t count = 0;
  const std::string e = escape(s, max_chars, &count);
  if (count <= max_chars) return "'" + e + "'";
  return fmt::format("'{}' ({} characters)", e, count);
}

bool valid_utf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    unsigned cp = 0;
    const std::size_t n = utf8_at(s, i, &cp);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string num(double v) {
  return shortest(v);
}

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
  // Keys made by --set have no line in the file: the section's own line stands for them.
  if (node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key)
        return it->first.Mark().line >= 0 ? it->first.Mark().line + 1 : key_line_;
  }
  return key_line_;
}

bool Section::written(const std::string& path) const {
  int line = 1;
  const YAML::Node n = find_path(src_->root, path, &line);
  return n.IsDefined() && !n.IsNull();
}

bool Section::overridden(const std::string& path) const {
  for (const std::string& o : src_->overrides)
    if (under(path, o)) return true;
  return false;
}

namespace {

// FILE:LINE: key 'a.b': msg, or FILE: --set o: key 'a.b': msg when the key is (under) the key
// of a --set o, or holds one: the exact one first, then the nearest one holding the key.
[[noreturn]] void raise(const Source& src, const std::string& kp, int line,
                        const std::string& msg) {
  const std::string *exact = nullptr, *holder = nullptr, *inside = nullptr;
  for (const std::string& o : src.overrides) {
    if (o == kp)
      exact = &o;
    else if (under(kp, o) && (!holder || o.size() > holder->size()))
      holder = &o;
    else if (!inside && under(o, kp))
      inside = &o;
  }
  const std::string* best = exact ? exact : holder ? holder : inside;
  if (best)
    throw ScenarioError(fmt::format("{}: --set {}: key '{}': {}", printable(src.file, 4096),
                                    printable(*best, 60), printable(kp, 60), msg));
  throw ScenarioError(fmt::format("{}:{}: key '{}': {}", printable(src.file, 4096),
                                  std::max(line, 1), printable(kp, 60), msg));
}

}  // namespace

void Section::fail(const std::string& key, const std::string& msg) const {
  raise(*src_, key_path(key), line_of(key), msg);
}

void Section::fail_path(const std::string& path, const std::string& msg) const {
  int line = 1;
  find_path(src_->root, path, &line);
  raise(*src_, path, line, msg);
}

void Section::fail_either(const std::string& key, const std::string& msg, const std::string& other,
                          const std::string& other_msg) const {
  if (!has(key) && written(other)) fail_path(other, other_msg);
  fail(key, msg);
}

double Section::parse_number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "must be a number");
  const std::string& s = n.Scalar();
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, fmt::format("must be a number (got {})", echo(s)));
  }
  if (!std::isfinite(v)) fail(key, fmt::format("must be a finite number (got {})", echo(s)));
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
      fail(key, fmt::format("must be true or false (got {})", echo(n.Scalar())));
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
    if (!valid_utf8(v)) fail(key, fmt::format("must be UTF-8 text (got {})", echo(v)));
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
  fail(key, fmt::format("must be one of {} (got {})", list, echo(v)));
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
      fail(key, fmt::format("item {} must be a list of whole numbers (got {})", i + 1,
                            row.IsScalar() ? echo(row.Scalar()) : std::string("a mapping")));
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
                         n[i].Mark().line >= 0 ? n[i].Mark().line + 1 : line_of(key));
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
      // The list, cut to keep the line short.
      std::string all;
      for (const std::string& c : known_) {
        if (all.size() > 150) {
          all += fmt::format(", ... ({} keys)", known_.size());
          break;
        }
        all += (all.empty() ? "" : ", ") + c;
      }
      msg += " (valid keys here: " + all + ")";
    }
    fail(k, msg);
  }
}

namespace {

constexpr std::size_t kMaxFileBytes = 16u << 20;  // a scenario is a few kB
constexpr std::size_t kMaxNodes = 1000000;        // values in one tree, aliases expanded
constexpr int kMaxDepth = 200;                    // deeper only by an alias to itself

// The whole file, or a ScenarioError saying why not (a folder, unreadable, too large).
std::string read_text(const std::string& file) {
  const std::string f = printable(file, 4096);
  // O_NONBLOCK: a FIFO without a writer does not block the open (reads block again below).
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0)
    throw ScenarioError(
        fmt::format("{}: cannot open the scenario file: {}", f, std::strerror(errno)));
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      throw ScenarioError(
          fmt::format("{}: cannot read the scenario file: {}", f, std::strerror(e)));
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > kMaxFileBytes) {
      ::close(fd);
      throw ScenarioError(
          fmt::format("{}: the scenario file is larger than {} MB", f, kMaxFileBytes >> 20));
    }
  }
  ::close(fd);
  return text;
}

// The line (1-based) of the "---" that starts the document whose first node is at `line`.
int document_start(const std::string& text, int line) {
  std::vector<std::size_t> starts{0};
  for (std::size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') starts.push_back(i + 1);
  for (int l = std::min<int>(line, static_cast<int>(starts.size())); l >= 1; --l)
    if (text.compare(starts[static_cast<std::size_t>(l - 1)], 3, "---") == 0) return l;
  return std::max(line, 1);
}

struct TreeWalk {
  const Source& src;
  const std::string& override;
  std::size_t nodes = 0;
};

[[noreturn]] void tree_error(const TreeWalk& w, const std::string& path, int line,
                             const std::string& msg) {
  const std::string key = path.empty() ? "" : fmt::format("key '{}': ", printable(path, 60));
  const std::string f = printable(w.src.file, 4096);
  if (!w.override.empty())
    throw ScenarioError(fmt::format("{}: --set {}: {}{}", f, printable(w.override, 60), key, msg));
  throw ScenarioError(fmt::format("{}:{}: {}{}", f, std::max(line, 1), key, msg));
}

void walk(TreeWalk& w, const YAML::Node& n, const std::string& path, int depth) {
  const int line = n.Mark().line + 1;
  if (++w.nodes > kMaxNodes)
    tree_error(w, path, line,
               fmt::format("the scenario has more than {} values (aliases expanded)", kMaxNodes));
  if (depth > kMaxDepth)
    tree_error(w, path, line,
               fmt::format("nested more than {} levels deep (an alias to itself?)", kMaxDepth));
  if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      walk(w, n[i], fmt::format("{}[{}]", path, i), depth + 1);
  } else if (n.IsMap()) {
    std::map<std::string, int> first;  // key -> its line
    for (auto it = n.begin(); it != n.end(); ++it) {
      // A copy: it-> returns a proxy that ends with this statement.
      const YAML::Node k = it->first;
      const int kl = k.Mark().line + 1;
      if (!k.IsScalar() && !k.IsNull())
        tree_error(w, path, kl, "a key must be a plain name, not a list or a mapping");
      if (k.IsNull() || k.Scalar().empty()) tree_error(w, path, kl, "a key is empty");
      const std::string kp = path.empty() ? k.Scalar() : path + "." + k.Scalar();
      const auto [at, fresh] = first.emplace(k.Scalar(), kl);
      if (!fresh)
        tree_error(w, kp, kl,
                   w.override.empty() ? fmt::format("duplicate key (first at line {})", at->second)
                                      : std::string("duplicate key (twice in the --set value)"));
      walk(w, it->second, kp, depth + 1);
    }
  }
}

}  // namespace

void check_tree(const YAML::Node& n, const std::string& path, const Source& src,
                const std::string& override) {
  TreeWalk w{src, override};
  walk(w, n, path, 0);
}

YAML::Node load_file(const std::string& file) {
  const std::string text = read_text(file);
  const std::string f = printable(file, 4096);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError(fmt::format("{}:{}: invalid YAML: nested more than {} levels deep", f,
                                    std::max(e.mark.line + 1, 1), e.depth()));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(
        fmt::format("{}:{}: invalid YAML: {}", f, std::max(e.mark.line + 1, 1), e.msg));
  }
  // A second document (after "---") would be silently dropped; an empty one is harmless.
  for (std::size_t k = 1; k < docs.size(); ++k)
    if (docs[k].IsDefined() && !docs[k].IsNull())
      throw ScenarioError(fmt::format("{}:{}: a second YAML document is not allowed", f,
                                      document_start(text, docs[k].Mark().line + 1)));
  if (docs.empty()) return YAML::Node();
  Source src;
  src.file = file;
  check_tree(docs[0], "", src);
  return docs[0];
}

namespace {

// A --set value: YAML, checked like the file.
YAML::Node parse_value(const std::string& assignment, const std::string& key,
                       const std::string& text, const Source& src) {
  YAML::Node value;
  const std::string a = printable(assignment);
  try {
    value = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ScenarioError(
        fmt::format("--set {}: invalid value: nested more than {} levels deep", a, e.depth()));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(fmt::format("--set {}: invalid value: {}", a, e.msg));
  }
  check_tree(value, key, src, key);
  return value;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& assignment, Source& src) {
  const std::string a = printable(assignment);
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(fmt::format("--set {}: expected key=value", a));
  const std::string key = assignment.substr(0, eq);
  if (!root.IsMap())
    throw ScenarioError(fmt::format("--set {}: the scenario is not a mapping of keys", a));
  // Walk the dotted path, creating mappings as needed (unknown keys are caught by finish()).
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const std::string& p : parts)
    if (p.empty() || p[0] == '[')
      throw ScenarioError(
          fmt::format("--set {}: a key name is missing in '{}'", a, printable(key)));
  const YAML::Node value = parse_value(assignment, key, assignment.substr(eq + 1), src);
  // A part may index a list: "uavs[1]" (0-based, as the error messages print it). An index
  // past any list (up to 20 digits and more) is reported as such, never converted blindly.
  constexpr std::size_t kNoIndex = static_cast<std::size_t>(-1);
  const auto split = [&](const std::string& part, std::string& name, std::string& idx) {
    const auto lb = part.find('[');
    name = part.substr(0, lb);
    if (lb == std::string::npos) return kNoIndex;
    const auto rb = part.find(']', lb);
    idx = part.substr(lb + 1, rb == std::string::npos ? rb : rb - lb - 1);
    if (rb != part.size() - 1 || idx.empty() ||
        idx.find_first_not_of("0123456789") != std::string::npos)
      throw ScenarioError(fmt::format("--set {}: bad list index in {}", a, echo(part)));
    std::size_t k = 0;
    const auto r = std::from_chars(idx.data(), idx.data() + idx.size(), k);
    return r.ec == std::errc() && k < kNoIndex ? k : kNoIndex - 1;
  };
  const auto element = [&](YAML::Node list, const std::string& name, std::size_t idx,
                           const std::string& idx_text) {
    if (!list.IsSequence())
      throw ScenarioError(fmt::format("--set {}: {} is not a list", a, echo(name)));
    if (idx >= list.size())
      throw ScenarioError(fmt::format("--set {}: {} has {} items (index {} given)", a, echo(name),
                                      list.size(), printable(idx_text, 40)));
    return list[idx];
  };
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    std::string name, idx_text;
    const std::size_t idx = split(parts[i], name, idx_text);
    YAML::Node next = chain.back()[name];
    // (YAML::Node assignment writes through; reset() rebinds the handle.)
    if (idx != kNoIndex) next.reset(element(next, name, idx, idx_text));
    if (next.IsDefined() && !next.IsNull() && !next.IsMap())
      throw ScenarioError(fmt::format("--set {}: {} is not a mapping", a, echo(parts[i])));
    if (!next.IsDefined() || next.IsNull()) {
      if (idx != kNoIndex)
        throw ScenarioError(fmt::format("--set {}: {} is not a mapping", a, echo(parts[i])));
      chain.back()[name] = YAML::Node(YAML::NodeType::Map);
      next.reset(chain.back()[name]);
    }
    chain.push_back(next);
  }
  std::string last, idx_text;
  const std::size_t idx = split(parts.back(), last, idx_text);
  if (idx != kNoIndex) {
    YAML::Node list = chain.back()[last];
    element(list, last, idx, idx_text) = value;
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
