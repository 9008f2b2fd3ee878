// Reading scenario YAML with errors that name file, line and key. Every key a section asks for
// is remembered, so finish() can reject unknown keys and suggest the nearest valid one. Every
// value actually used (given or default) is copied into a resolved tree, written out as the
// run's scenario.yaml.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace slung::scenario {

// A bad input: what() is "FILE:LINE: key 'a.b': message".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where the document came from: file name and the keys overridden on the command line.
struct Source {
  std::string file;
  std::set<std::string> overrides;  // dotted keys set with --set
  YAML::Node root;                  // the document, overrides applied (for Section::written())
};

// A value as error messages echo it: quoted, control characters and bytes that are not UTF-8
// escaped (\n, \xff), cut at max_chars characters ('aaaa…' (200000 characters)).
std::string echo(const std::string& s, std::size_t max_chars = 80);
// The same without the quotes and the count (key paths, file names in messages).
std::string printable(const std::string& s, std::size_t max_chars = 120);
bool valid_utf8(const std::string& s);
// A number for a message: shortest round-trip text.
std::string num(double v);

// A constraint on a number; returns an empty string when v is acceptable.
using Check = std::function<std::string(double v)>;
Check positive();
Check non_negative();
Check in_range(double lo, double hi);

class Section {
 public:
  // key_line: line of this section's own key in its parent (reported for missing keys).
  Section(YAML::Node node, std::string path, std::shared_ptr<const Source> src, YAML::Node out,
          int key_line = 1);

  // Scalars. The default is used (and recorded) when the key is absent.
  double number(const std::string& key, double def, const Check& check = {});
  double required_number(const std::string& key, const Check& check = {});
  long integer(const std::string& key, long def, long lo, long hi);
  bool boolean(const std::string& key, bool def);
  std::string text(const std::string& key, const std::string& def);
  std::string choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& options);
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& def, const Check& check = {});
  Eigen::VectorXd vector(const std::string& key, const Eigen::VectorXd& def, Eigen::Index size,
                         const Check& check = {});
  // A list of lists of whole numbers in [lo, hi], e.g. an adjacency list [[2, 3], [1], [1]].
  std::vector<std::vector<long>> integer_lists(const std::string& key, long lo, long hi);
  bool has(const std::string& key) const;
  // Whether the user wrote a key of the document (a full dotted path such as "sim.dt" or
  // "uavs[1].mass"), in the file or with --set; and whether --set gave it (or a mapping or
  // list holding it).
  bool written(const std::string& path) const;
  bool overridden(const std::string& path) const;
  // Accepts a key without reading it (it is neither checked nor copied to the resolved tree).
  void allow(const std::string& key) { known_.insert(key); }

  // Nested mapping (absent -> empty section filled with defaults) and list of mappings.
  Section child(const std::string& key);
  std::vector<Section> list(const std::string& key);

  // Rejects keys never asked for, with the nearest known key as a suggestion.
  void finish() const;

  // An error located at this section's key (or the section itself when key is empty).
  [[noreturn]] void fail(const std::string& key, const std::string& msg) const;
  // An error located at a key of any section (a full dotted path, e.g. "sim.dt").
  [[noreturn]] void fail_path(const std::string& path, const std::string& msg) const;
  // A check between this section's key and another key (a full path) failed: reported at key
  // when the user wrote it (msg), else at other, whose value made key's default invalid
  // (other_msg, which should name the default and say to set it).
  [[noreturn]] void fail_either(const std::string& key, const std::string& msg,
                                const std::string& other, const std::string& other_msg) const;
  std::string key_path(const std::string& key) const;

 private:
  YAML::Node value(const std::string& key) const;
  int line_of(const std::string& key) const;
  double parse_number(const YAML::Node& n, const std::string& key) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<const Source> src_;
  YAML::Node out_;
  std::set<std::string> known_;
  int key_line_ = 1;
};

// Loads a file (at most 16 MB) as one YAML document; unreadable files, syntax errors, a second
// document and duplicate keys become ScenarioError with the file and line. An empty file (or
// one of comments only) gives a null node.
YAML::Node load_file(const std::string& file);

// Rejects duplicate keys (yaml-cpp keeps both pairs, lookup returns the first), keys that are
// not plain names, and trees too deep or too large (aliases expanded), at every level of n.
// path: the dotted key path of n; override: the --set key when n is a --set value ("" for the
// file).
void check_tree(const YAML::Node& n, const std::string& path, const Source& src,
                const std::string& override = "");

// Applies "a.b.c=value" (value parsed as YAML) to the document; records the key in src.
void apply_override(YAML::Node& root, const std::string& assignment, Source& src);

// Levenshtein distance, for suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace slung::scenario
