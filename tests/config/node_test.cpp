#include "wavecue/config/node.hpp"

#include <gtest/gtest.h>

#include <cmath>

using wavecue::config::ConfigError;
using wavecue::config::Node;

namespace {

// Returns the message of the ConfigError `f` throws, or "" if it throws nothing.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNode, ReadsTypedValues) {
  auto n = Node::load_string("a_m: 1.5\nb: 3\nc: true\nd: fast\nv: [1, 2, 3]\n", "t.yaml");
  EXPECT_DOUBLE_EQ(n.number("a_m", 0, 2), 1.5);
  EXPECT_EQ(n.integer("b", 0, 10), 3);
  EXPECT_TRUE(n.boolean("c"));
  EXPECT_EQ(n.choice("d", {"slow", "fast"}), "fast");
  auto v = n.vec<3>("v", 0, 5);
  EXPECT_DOUBLE_EQ(v[2], 3.0);
  EXPECT_NO_THROW(n.finish());
}

TEST(ConfigNode, OutOfRangeNamesFileLineKeyValueAndRange) {
  auto n = Node::load_string("engine:\n  inertia_kg_m2: -3\n", "boat.yaml");
  const auto msg = error_of([&] { n.child("engine").number("inertia_kg_m2", 0.01, 1000); });
  EXPECT_NE(msg.find("boat.yaml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("engine.inertia_kg_m2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'-3'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0.01, 1000]"), std::string::npos) << msg;
}

TEST(ConfigNode, RefusesNonFiniteAndNonNumbers) {
  auto n = Node::load_string("x: .nan\ny: .inf\nz: ten\n", "t.yaml");
  EXPECT_NE(error_of([&] { n.number("x", -1e9, 1e9); }), "");
  EXPECT_NE(error_of([&] { n.number("y", -1e9, 1e9); }), "");
  EXPECT_NE(error_of([&] { n.number("z", -1e9, 1e9); }).find("must be a number"),
            std::string::npos);
}

TEST(ConfigNode, MissingRequiredKeyIsAnError) {
  auto n = Node::load_string("a: 1\n", "t.yaml");
  EXPECT_NE(error_of([&] { n.number("b", 0, 1); }).find("b is required"), std::string::npos);
}

TEST(ConfigNode, UnknownKeysAreErrorsEvenInNestedMaps) {
  auto n = Node::load_string("a: 1\nsub:\n  good: 2\n  tpyo: 3\n", "t.yaml");
  n.number("a", 0, 5);
  n.child("sub").number("good", 0, 5);
  const auto msg = error_of([&] { n.finish(); });
  EXPECT_NE(msg.find("sub.tpyo"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
}

TEST(ConfigNode, UnreadTopLevelKeyIsAnError) {
  auto n = Node::load_string("a: 1\nb: 2\n", "t.yaml");
  n.number("a", 0, 5);
  EXPECT_NE(error_of([&] { n.finish(); }).find("t.yaml:2: b"), std::string::npos);
}

TEST(ConfigNode, TableRefusesNonIncreasingXAndNaN) {
  auto ok = Node::load_string("t: [[0, 1], [1, 3]]\n", "t.yaml");
  auto f = ok.table("t", 0, 10, 0, 10);
  EXPECT_DOUBLE_EQ(f(0.5), 2.0);
  EXPECT_DOUBLE_EQ(f(-1.0), 1.0);  // clamped
  EXPECT_DOUBLE_EQ(f(5.0), 3.0);
  auto bad = Node::load_string("t: [[0, 1], [0, 3]]\nu: [[0, .nan]]\n", "t.yaml");
  EXPECT_NE(error_of([&] { bad.table("t", 0, 10, 0, 10); }).find("strictly increasing"),
            std::string::npos);
  EXPECT_NE(error_of([&] { bad.table("u", 0, 10, 0, 10); }), "");
}

TEST(ConfigNode, MissingAndMalformedFiles) {
  EXPECT_NE(error_of([] { Node::load_file("/nonexistent/x.yaml"); }).find("cannot open"),
            std::string::npos);
  EXPECT_NE(error_of([] { Node::load_string("a: [1, 2\n", "bad.yaml"); }).find("not valid YAML"),
            std::string::npos);
  EXPECT_NE(error_of([] { Node::load_string("- 1\n- 2\n", "list.yaml"); }).find("mapping"),
            std::string::npos);
}

TEST(ConfigNode, ItemsAreTrackedForUnknownKeys) {
  auto n = Node::load_string("legs:\n  - {a: 1}\n  - {a: 2, b: 3}\n", "t.yaml");
  for (auto& it : n.items("legs", 1, 6)) it.number("a", 0, 5);
  EXPECT_NE(error_of([&] { n.finish(); }).find("legs[1].b"), std::string::npos);
}

}  // namespace
