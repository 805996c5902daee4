#pragma once
// Validated, typed access to a YAML configuration file.
//
// Rules (docs/conventions.md, "Configuration"):
//  - every value is read through a typed accessor that states its allowed range;
//  - a bad value is refused with the file, line, key, value and allowed range;
//  - keys nobody read are errors (finish() on the root walks the whole tree), so a typo
//    never silently falls back to a default;
//  - all of this happens once at load time; nothing here is used in a real-time path.
//
// Example:
//   auto root = config::Node::load_file("config/boat/brio620.yaml");
//   double rho = root.child("hull").number("rigid_density_kg_m3", 1.0, 5000.0);
//   root.finish();   // throws ConfigError listing any unknown keys

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wavecue/core/piecewise_linear.hpp"

namespace wavecue::config {

/// Every configuration problem. what() is one line a person can act on.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Node {
 public:
  /// Throws ConfigError naming the file if it is missing, unreadable or not valid YAML, or if
  /// its top level is not a mapping.
  static Node load_file(const std::string& path);
  /// Same for text already in memory; `name` stands for the file in messages.
  static Node load_string(const std::string& text, const std::string& name);

  const std::string& file() const;
  /// Dotted key path of this node from the root ("" for the root, "engine.torque").
  const std::string& path() const { return path_; }
  bool has(std::string_view key) const;

  double number(std::string_view key, double min, double max) const;
  double number_or(std::string_view key, double fallback, double min, double max) const;
  std::int64_t integer(std::string_view key, std::int64_t min, std::int64_t max) const;
  std::int64_t integer_or(std::string_view key, std::int64_t fallback, std::int64_t min,
                          std::int64_t max) const;
  bool boolean(std::string_view key) const;
  bool boolean_or(std::string_view key, bool fallback) const;
  std::string text(std::string_view key) const;
  std::string text_or(std::string_view key, std::string_view fallback) const;
  /// A string that must be one of `allowed`.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed) const;
  std::string choice_or(std::string_view key, std::string_view fallback,
                        const std::vector<std::string>& allowed) const;

  /// A list of numbers, each in [min, max], with a count in [min_count, max_count].
  std::vector<double> numbers(std::string_view key, std::size_t min_count,
                              std::size_t max_count, double min, double max) const;
  template <std::size_t N>
  std::array<double, N> vec(std::string_view key, double min, double max) const {
    auto v = numbers(key, N, N, min, max);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  template <std::size_t N>
  std::array<double, N> vec_or(std::string_view key, std::array<double, N> fallback, double min,
                               double max) const {
    return has(key) ? vec<N>(key, min, max) : fallback;
  }

  /// A piecewise-linear table written as a list of [x, y] pairs, x strictly increasing.
  PiecewiseLinear table(std::string_view key, double x_min, double x_max, double y_min,
                        double y_max) const;

  /// A required mapping below this one.
  Node child(std::string_view key) const;
  /// An optional mapping; std::nullopt if absent.
  std::optional<Node> child_opt(std::string_view key) const;
  /// A required sequence of mappings.
  std::vector<Node> items(std::string_view key, std::size_t min_count,
                          std::size_t max_count) const;

  /// Walks every mapping reached so far from this node and refuses any key never read.
  /// Call once on the root after reading everything.
  void finish() const;

  /// Throws ConfigError "file:line: key = value: message". For cross-field checks.
  [[noreturn]] void fail(std::string_view key, std::string_view message) const;

  struct Tracker;  // implementation detail, public only for the .cpp

 private:
  Node(std::shared_ptr<Tracker> t, YAML::Node n, std::string path);
  YAML::Node get(std::string_view key) const;  // marks the key as read
  std::string where(std::string_view key) const;
  std::string key_path(std::string_view key) const;
  std::string show(std::string_view key) const;

  std::shared_ptr<Tracker> tracker_;
  YAML::Node node_;
  std::string path_;
};

}  // namespace wavecue::config
