#include "wavecue/config/node.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace wavecue::config {

// One Tracker per mapping node: which keys were read, and the trackers of children reached.
struct Node::Tracker {
  std::string file;
  std::set<std::string, std::less<>> read;
  std::vector<std::pair<std::shared_ptr<Tracker>, std::pair<YAML::Node, std::string>>> children;
};

namespace {

std::string fmt_num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string range_text(double lo, double hi) {
  return "[" + fmt_num(lo) + ", " + fmt_num(hi) + "]";
}

}  // namespace

Node::Node(std::shared_ptr<Tracker> t, YAML::Node n, std::string path)
    : tracker_(std::move(t)), node_(std::move(n)), path_(std::move(path)) {}

Node Node::load_string(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) +
                      ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw ConfigError(name + ": the top level must be a mapping of keys to values");
  auto t = std::make_shared<Tracker>();
  t->file = name;
  return Node(t, root, "");
}

Node Node::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the config file (missing or unreadable)");
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": error while reading the config file");
  return load_string(ss.str(), path);
}

const std::string& Node::file() const { return tracker_->file; }

std::string Node::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

std::string Node::where(std::string_view key) const {
  std::string w = tracker_->file;
  YAML::Node n = node_[std::string(key)];
  const auto m = n.IsDefined() ? n.Mark() : node_.Mark();
  if (m.line >= 0) w += ":" + std::to_string(m.line + 1);
  return w + ": " + key_path(key);
}

std::string Node::show(std::string_view key) const {
  YAML::Node n = node_[std::string(key)];
  if (!n.IsDefined()) return "(missing)";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

void Node::fail(std::string_view key, std::string_view message) const {
  throw ConfigError(where(key) + " = " + show(key) + ": " + std::string(message));
}

bool Node::has(std::string_view key) const { return node_[std::string(key)].IsDefined(); }

YAML::Node Node::get(std::string_view key) const {
  YAML::Node n = node_[std::string(key)];
  if (!n.IsDefined())
    throw ConfigError(tracker_->file + ": " + key_path(key) + " is required but missing");
  tracker_->read.emplace(key);
  return n;
}

namespace {
bool parse_double(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  const std::string& s = n.Scalar();
  // yaml-cpp accepts .nan/.inf; we refuse non-finite values explicitly below.
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return !s.empty();
}
}  // namespace

double Node::number(std::string_view key, double min, double max) const {
  YAML::Node n = get(key);
  double v = 0;
  if (!parse_double(n, v)) fail(key, "must be a number in " + range_text(min, max));
  if (!std::isfinite(v) || v < min || v > max)
    fail(key, "out of range: allowed " + range_text(min, max));
  return v;
}

double Node::number_or(std::string_view key, double fallback, double min, double max) const {
  return has(key) ? number(key, min, max) : fallback;
}

std::int64_t Node::integer(std::string_view key, std::int64_t min, std::int64_t max) const {
  YAML::Node n = get(key);
  std::int64_t v = 0;
  bool ok = n.IsScalar();
  if (ok) {
    try {
      v = n.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      ok = false;
    }
  }
  const std::string allowed = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!ok) fail(key, "must be a whole number in " + allowed);
  if (v < min || v > max) fail(key, "out of range: allowed " + allowed);
  return v;
}

std::int64_t Node::integer_or(std::string_view key, std::int64_t fallback, std::int64_t min,
                              std::int64_t max) const {
  return has(key) ? integer(key, min, max) : fallback;
}

bool Node::boolean(std::string_view key) const {
  YAML::Node n = get(key);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail(key, "must be true or false");
}

bool Node::boolean_or(std::string_view key, bool fallback) const {
  return has(key) ? boolean(key) : fallback;
}

std::string Node::text(std::string_view key) const {
  YAML::Node n = get(key);
  if (!n.IsScalar()) fail(key, "must be a string");
  return n.Scalar();
}

std::string Node::text_or(std::string_view key, std::string_view fallback) const {
  return has(key) ? text(key) : std::string(fallback);
}

std::string Node::choice(std::string_view key, const std::vector<std::string>& allowed) const {
  std::string v = text(key);
  for (const auto& a : allowed)
    if (a == v) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  fail(key, "must be one of: " + list);
}

std::string Node::choice_or(std::string_view key, std::string_view fallback,
                            const std::vector<std::string>& allowed) const {
  return has(key) ? choice(key, allowed) : std::string(fallback);
}

std::vector<double> Node::numbers(std::string_view key, std::size_t min_count,
                                  std::size_t max_count, double min, double max) const {
  YAML::Node n = get(key);
  const std::string count = min_count == max_count
                                ? std::to_string(min_count)
                                : std::to_string(min_count) + " to " + std::to_string(max_count);
  if (!n.IsSequence() || n.size() < min_count || n.size() > max_count)
    fail(key, "must be a list of " + count + " numbers, each in " + range_text(min, max));
  std::vector<double> out;
  out.reserve(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0;
    if (!parse_double(n[i], v) || !std::isfinite(v) || v < min || v > max)
      fail(key, "element " + std::to_string(i) + " out of range: each must be in " +
                    range_text(min, max));
    out.push_back(v);
  }
  return out;
}

PiecewiseLinear Node::table(std::string_view key, double x_min, double x_max, double y_min,
                            double y_max) const {
  YAML::Node n = get(key);
  const std::string shape = "must be a list of 1 to " +
                            std::to_string(PiecewiseLinear::kMaxPoints) +
                            " [x, y] pairs, x strictly increasing in " +
                            range_text(x_min, x_max) + ", y in " + range_text(y_min, y_max);
  if (!n.IsSequence() || n.size() < 1 || n.size() > PiecewiseLinear::kMaxPoints) fail(key, shape);
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double x = 0, y = 0;
    if (!n[i].IsSequence() || n[i].size() != 2 || !parse_double(n[i][0], x) ||
        !parse_double(n[i][1], y))
      fail(key, "row " + std::to_string(i) + " is not an [x, y] pair of numbers; " + shape);
    if (!std::isfinite(x) || x < x_min || x > x_max)
      fail(key, "row " + std::to_string(i) + ": x out of range; " + shape);
    if (!std::isfinite(y) || y < y_min || y > y_max)
      fail(key, "row " + std::to_string(i) + ": y out of range; " + shape);
    if (!xs.empty() && !(x > xs.back()))
      fail(key, "row " + std::to_string(i) + ": x is not strictly increasing; " + shape);
    xs.push_back(x);
    ys.push_back(y);
  }
  return PiecewiseLinear(xs, ys);
}

Node Node::child(std::string_view key) const {
  YAML::Node n = get(key);
  if (!n.IsMap()) fail(key, "must be a mapping of keys to values");
  auto t = std::make_shared<Tracker>();
  t->file = tracker_->file;
  tracker_->children.push_back({t, {n, key_path(key)}});
  return Node(t, n, key_path(key));
}

std::optional<Node> Node::child_opt(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<Node> Node::items(std::string_view key, std::size_t min_count,
                              std::size_t max_count) const {
  YAML::Node n = get(key);
  if (!n.IsSequence() || n.size() < min_count || n.size() > max_count)
    fail(key, "must be a list of " + std::to_string(min_count) + " to " +
                  std::to_string(max_count) + " mappings");
  std::vector<Node> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap())
      throw ConfigError(where(key) + "[" + std::to_string(i) + "]: must be a mapping");
    auto t = std::make_shared<Tracker>();
    t->file = tracker_->file;
    tracker_->children.push_back({t, {n[i], p}});
    out.push_back(Node(t, n[i], p));
  }
  return out;
}

void Node::finish() const {
  std::vector<std::string> unknown;
  for (const auto& kv : node_) {
    const std::string k = kv.first.Scalar();
    if (!tracker_->read.contains(k)) unknown.push_back(k);
  }
  if (!unknown.empty()) {
    std::string known;
    for (const auto& k : tracker_->read) known += (known.empty() ? "" : ", ") + k;
    throw ConfigError(where(unknown.front()) + ": unknown key (a typo?)" +
                      (unknown.size() > 1 ? " and " + std::to_string(unknown.size() - 1) +
                                                " more unknown key(s)"
                                          : "") +
                      "; keys read here: " + (known.empty() ? "(none)" : known));
  }
  for (const auto& [t, np] : tracker_->children) Node(t, np.first, np.second).finish();
}

}  // namespace wavecue::config
