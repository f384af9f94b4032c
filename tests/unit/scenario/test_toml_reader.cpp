// Unit tests for core/scenario/toml_reader: NumberRange, nearest_key and the
// validating TomlTable reader (values, defaults, error messages, unknown keys).
#include "core/scenario/toml_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "tests/unit/support/scenario_errors.hpp"

namespace barsim {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using test::scenario_error_of;

/// A parsed document and its root table as TomlTable, file name "t.toml".
struct Doc {
  explicit Doc(std::string_view text) : root(toml::parse(text, std::string_view{"t.toml"})) {}
  TomlTable top() const { return TomlTable(root, "", std::make_shared<const std::string>("t.toml")); }
  toml::table root;
};

// ---------------------------------------------------------------- NumberRange

TEST(NumberRange, AnyAcceptsEveryFiniteNumberOnly) {
  const NumberRange r = NumberRange::any();
  EXPECT_TRUE(r.contains(0.0));
  EXPECT_TRUE(r.contains(-1e300));
  EXPECT_TRUE(r.contains(1e300));
  EXPECT_FALSE(r.contains(kInf));
  EXPECT_FALSE(r.contains(-kInf));
  EXPECT_FALSE(r.contains(kNaN));
  EXPECT_EQ(r.describe(), "a finite number");
}

TEST(NumberRange, PositiveExcludesZero) {
  const NumberRange r = NumberRange::positive();
  EXPECT_FALSE(r.contains(0.0));
  EXPECT_FALSE(r.contains(-1e-300));
  EXPECT_TRUE(r.contains(1e-300));
  EXPECT_TRUE(r.contains(1e300));
  EXPECT_FALSE(r.contains(kInf));
  EXPECT_FALSE(r.contains(kNaN));
  EXPECT_EQ(r.describe(), "a finite number > 0");
}

TEST(NumberRange, NonNegativeIncludesZero) {
  const NumberRange r = NumberRange::non_negative();
  EXPECT_TRUE(r.contains(0.0));
  EXPECT_TRUE(r.contains(2.5));
  EXPECT_FALSE(r.contains(-1e-300));
  EXPECT_FALSE(r.contains(kInf));
  EXPECT_EQ(r.describe(), "a finite number >= 0");
}

TEST(NumberRange, BetweenIsClosed) {
  const NumberRange r = NumberRange::between(-1.0, 2.0);
  EXPECT_TRUE(r.contains(-1.0));
  EXPECT_TRUE(r.contains(2.0));
  EXPECT_TRUE(r.contains(0.5));
  EXPECT_FALSE(r.contains(-1.0000001));
  EXPECT_FALSE(r.contains(2.0000001));
  EXPECT_EQ(r.describe(), "a number in [-1, 2]");
}

TEST(NumberRange, OpenAndHalfOpenBounds) {
  const NumberRange open{-90.0, 90.0, false, false};
  EXPECT_FALSE(open.contains(-90.0));
  EXPECT_FALSE(open.contains(90.0));
  EXPECT_TRUE(open.contains(89.999));
  EXPECT_EQ(open.describe(), "a number in (-90, 90)");

  const NumberRange half{0.0, 1.0, false, true};
  EXPECT_FALSE(half.contains(0.0));
  EXPECT_TRUE(half.contains(1.0));
  EXPECT_EQ(half.describe(), "a number in (0, 1]");
}

TEST(NumberRange, UpperBoundOnly) {
  const NumberRange below{-kInf, 5.0, true, false};
  EXPECT_TRUE(below.contains(-1e300));
  EXPECT_FALSE(below.contains(5.0));
  EXPECT_FALSE(below.contains(-kInf));
  EXPECT_EQ(below.describe(), "a finite number < 5");
  const NumberRange at_most{-kInf, 5.0, true, true};
  EXPECT_TRUE(at_most.contains(5.0));
  EXPECT_EQ(at_most.describe(), "a finite number <= 5");
}

// ---------------------------------------------------------------- nearest_key

TEST(NearestKey, SuggestsTheClosestCandidate) {
  const std::vector<std::string> keys{"attachment", "cable_length", "id", "mass"};
  EXPECT_EQ(nearest_key("cable_lenght", keys), "cable_length");
  EXPECT_EQ(nearest_key("cablelength", keys), "cable_length");
  EXPECT_EQ(nearest_key("attachement", keys), "attachment");
  EXPECT_EQ(nearest_key("mas", keys), "mass");
  EXPECT_EQ(nearest_key("mass", keys), "mass");
}

TEST(NearestKey, NothingWhenNoCandidateIsClose) {
  const std::vector<std::string> keys{"attachment", "cable_length", "id", "mass"};
  EXPECT_EQ(nearest_key("velocity", keys), "");
  EXPECT_EQ(nearest_key("completely_different", keys), "");
  EXPECT_EQ(nearest_key("cable_length", {}), "");
}

TEST(NearestKey, ToleranceGrowsWithKeyLength) {
  // At most 1 edit for keys of up to 3 characters, else max(2, |key| / 3);
  // a transposition counts as one edit.
  EXPECT_EQ(nearest_key("kpx__", {"kp_x"}), "kp_x");                            // 2 edits, short key
  EXPECT_EQ(nearest_key("xy", {"g"}), "");                                      // 2 edits on a 2-character key
  EXPECT_EQ(nearest_key("nmae", {"name"}), "name");                             // one transposition
  EXPECT_EQ(nearest_key("k", {"kp_xy"}), "");                                   // 4 edits
  EXPECT_EQ(nearest_key("control_prd", {"control_period"}), "control_period");  // 3 edits, 11/3 = 3
  EXPECT_EQ(nearest_key("contr_prd", {"control_period"}), "");                  // 5 edits, 9/3 = 3
}

TEST(NearestKey, PrefersTheSmallerDistance) {
  EXPECT_EQ(nearest_key("kp_y", {"kd_x", "kp_y"}), "kp_y");
  EXPECT_EQ(nearest_key("kp_yy", {"kd_x", "kp_y"}), "kp_y");
  EXPECT_EQ(nearest_key("kd_xx", {"kp_y", "kd_x"}), "kd_x");
}

// ---------------------------------------------------------------- TomlTable: values

TEST(TomlTable, ReadsNumbersIntegersAndFallbacks) {
  Doc doc("a = 1.5\nb = 2\n");
  TomlTable t = doc.top();
  EXPECT_TRUE(t.has("a"));
  EXPECT_FALSE(t.has("z"));
  EXPECT_DOUBLE_EQ(t.number("a", std::nullopt, NumberRange::positive()), 1.5);
  EXPECT_DOUBLE_EQ(t.number("b", std::nullopt, NumberRange::positive()), 2.0);  // an integer is a number
  EXPECT_DOUBLE_EQ(t.number("z", 7.25, NumberRange::positive()), 7.25);
  EXPECT_EQ(t.integer("b", std::nullopt, 1, 3), 2);
  EXPECT_EQ(t.integer("y", 42, 1, 3), 42);  // the fallback is not range-checked
  EXPECT_NO_THROW(t.reject_unknown_keys());
}

TEST(TomlTable, MissingRequiredNumberNamesTableLineAndExpectation) {
  Doc doc("x = 1\n\n[world.bar]\nmass = 1.0\n");
  TomlTable top = doc.top();
  std::optional<TomlTable> world = top.table("world");
  ASSERT_TRUE(world.has_value());
  std::optional<TomlTable> bar = world->table("bar");
  ASSERT_TRUE(bar.has_value());
  EXPECT_EQ(bar->line(), 3);
  EXPECT_EQ(bar->key_path("inertia"), "world.bar.inertia");
  EXPECT_EQ(scenario_error_of([&] { bar->number("inertia", std::nullopt, NumberRange::positive()); }),
            "t.toml:3: missing required key world.bar.inertia (expected a finite number > 0)");
}

TEST(TomlTable, WrongTypeAndOutOfRangeNumbers) {
  Doc doc("s = \"heavy\"\nb = true\nneg = -1\nzero = 0\nbig = inf\nnot = nan\n");
  TomlTable t = doc.top();
  EXPECT_EQ(scenario_error_of([&] { t.number("s", std::nullopt, NumberRange::positive()); }),
            "t.toml:1: s = \"heavy\" is invalid: expected a finite number > 0");
  // A boolean is not a number (its value is rendered as 1 today; only the rest is checked).
  EXPECT_THAT(scenario_error_of([&] { t.number("b", std::nullopt, NumberRange::any()); }), HasSubstr("t.toml:2: b = "));
  EXPECT_THAT(scenario_error_of([&] { t.number("b", std::nullopt, NumberRange::any()); }),
              HasSubstr(" is invalid: expected a finite number"));
  EXPECT_EQ(scenario_error_of([&] { t.number("neg", std::nullopt, NumberRange::non_negative()); }),
            "t.toml:3: neg = -1 is invalid: expected a finite number >= 0");
  EXPECT_EQ(scenario_error_of([&] { t.number("zero", std::nullopt, NumberRange::positive()); }),
            "t.toml:4: zero = 0 is invalid: expected a finite number > 0");
  EXPECT_EQ(scenario_error_of([&] { t.number("big", std::nullopt, NumberRange::any()); }),
            "t.toml:5: big = inf is invalid: expected a finite number");
  EXPECT_EQ(scenario_error_of([&] { t.number("not", 1.0, NumberRange::any()); }),
            "t.toml:6: not = nan is invalid: expected a finite number");
}

TEST(TomlTable, IntegerRejectsFloatsAndOutOfRange) {
  Doc doc("f = 2.5\nlow = 0\nhigh = 3\ns = \"1\"\n");
  TomlTable t = doc.top();
  EXPECT_EQ(scenario_error_of([&] { t.integer("f", std::nullopt, 1, 2); }),
            "t.toml:1: f = 2.5 is invalid: expected an integer in [1, 2]");
  EXPECT_EQ(scenario_error_of([&] { t.integer("low", std::nullopt, 1, 2); }),
            "t.toml:2: low = 0 is invalid: expected an integer in [1, 2]");
  EXPECT_EQ(scenario_error_of([&] { t.integer("high", std::nullopt, 1, 2); }),
            "t.toml:3: high = 3 is invalid: expected an integer in [1, 2]");
  EXPECT_THAT(scenario_error_of([&] { t.integer("s", std::nullopt, 1, 2); }),
              HasSubstr("expected an integer in [1, 2]"));
  EXPECT_EQ(scenario_error_of([&] { t.integer("missing", std::nullopt, 1, 2); }),
            "t.toml:1: missing required key missing (expected an integer in [1, 2])");
}

TEST(TomlTable, TextWithAndWithoutAllowedValues) {
  Doc doc("mode = \"explicit\"\nbad = \"Explicit\"\nnum = 3\n");
  TomlTable t = doc.top();
  EXPECT_EQ(t.text("mode", std::nullopt, {"designed", "explicit"}), "explicit");
  EXPECT_EQ(t.text("bad", std::nullopt), "Explicit");
  EXPECT_EQ(t.text("absent", "fallback"), "fallback");
  EXPECT_EQ(scenario_error_of([&] {
              t.text("bad", std::nullopt, {"designed", "explicit"});
            }),
            "t.toml:2: bad = \"Explicit\" is invalid: expected one of \"designed\", \"explicit\"");
  EXPECT_EQ(scenario_error_of([&] { t.text("num", std::nullopt); }), "t.toml:3: num = 3 is invalid: expected a string");
  EXPECT_EQ(scenario_error_of([&] {
              t.text("absent", std::nullopt, {"a", "b"});
            }),
            "t.toml:1: missing required key absent (expected one of \"a\", \"b\")");
}

TEST(TomlTable, Vector3) {
  Doc doc(
      "v = [1, 2.5, -3]\nshort = [1, 2]\nlong = [1, 2, 3, 4]\nstr = [1, \"a\", 3]\n"
      "inf = [1, inf, 3]\nscalar = 1.0\n");
  TomlTable t = doc.top();
  EXPECT_EQ(t.vector3("v", std::nullopt), Vector3(1.0, 2.5, -3.0));
  EXPECT_EQ(t.vector3("absent", Vector3(0.0, 0.0, 1.0)), Vector3(0.0, 0.0, 1.0));
  const std::string expected = "expected an array of 3 finite numbers, e.g. [0.0, 0.0, 1.0]";
  for (const char* key : {"short", "long", "str", "inf", "scalar"}) {
    const std::string message = scenario_error_of([&] { t.vector3(key, std::nullopt); });
    EXPECT_THAT(message, HasSubstr(std::string(key) + " = ")) << key;
    EXPECT_THAT(message, HasSubstr(expected)) << key;
  }
  EXPECT_THAT(scenario_error_of([&] { t.vector3("short", std::nullopt); }), HasSubstr("t.toml:2: short = "));
  EXPECT_EQ(scenario_error_of([&] { t.vector3("absent", std::nullopt); }),
            "t.toml:1: missing required key absent (" + expected + ")");
}

TEST(TomlTable, NumberArray) {
  Doc doc(
      "a = [0.5, 1]\nshort = [0.5]\nlong = [0.5, 1, 1]\nstr = [0.5, \"a\"]\nout = [0.5, 0]\n"
      "nan = [nan, 1]\nscalar = 0.5\n");
  TomlTable t = doc.top();
  const NumberRange unit{0.0, 1.0, false, true};
  EXPECT_EQ(t.number_array("a", 2, std::nullopt, unit), (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(t.number_array("absent", 2, std::vector<double>{1.0, 1.0}, unit), (std::vector<double>{1.0, 1.0}));
  const std::string expected = "expected an array of 2 numbers, each a number in (0, 1]";
  for (const char* key : {"short", "long", "str", "out", "nan", "scalar"}) {
    const std::string message = scenario_error_of([&] { t.number_array(key, 2, std::nullopt, unit); });
    EXPECT_THAT(message, HasSubstr(std::string(key) + " = ")) << key;
    EXPECT_THAT(message, HasSubstr(expected)) << key;
  }
  EXPECT_EQ(scenario_error_of([&] { t.number_array("out", 2, std::nullopt, unit); }),
            "t.toml:5: out = [0.5, 0] is invalid: " + expected);
  EXPECT_EQ(scenario_error_of([&] { t.number_array("absent", 2, std::nullopt, unit); }),
            "t.toml:1: missing required key absent (" + expected + ")");
}

// ---------------------------------------------------------------- TomlTable: structure

TEST(TomlTable, NestedTablesCarryTheirKeyPath) {
  Doc doc("[control]\ngains = \"designed\"\n\n[control.saturation]\nposition_x = 0.5\n");
  TomlTable top = doc.top();
  EXPECT_FALSE(top.table("absent").has_value());
  std::optional<TomlTable> control = top.table("control");
  ASSERT_TRUE(control.has_value());
  std::optional<TomlTable> saturation = control->table("saturation");
  ASSERT_TRUE(saturation.has_value());
  EXPECT_EQ(saturation->key_path("position_x"), "control.saturation.position_x");
  EXPECT_EQ(saturation->line(), 4);
  EXPECT_EQ(saturation->line_of("position_x"), 5);
  EXPECT_EQ(saturation->line_of("absent"), 4);  // a missing key is located at its table
  EXPECT_EQ(scenario_error_of([&] { saturation->number("position_x", std::nullopt, NumberRange::between(1.0, 2.0)); }),
            "t.toml:5: control.saturation.position_x = 0.5 is invalid: expected a number in [1, 2]");
}

TEST(TomlTable, TableOfWrongType) {
  Doc doc("world = 3\n");
  TomlTable top = doc.top();
  EXPECT_EQ(scenario_error_of([&] { top.table("world"); }), "t.toml:1: world = 3 is invalid: expected a table [world]");
}

TEST(TomlTable, ArrayOfTablesIndexesEntriesFromZero) {
  Doc doc("[[vehicle]]\nid = 1\n\n[[vehicle]]\nid = 2\nmass = -1\n");
  TomlTable top = doc.top();
  EXPECT_TRUE(top.array_of_tables("absent").empty());
  std::vector<TomlTable> entries = top.array_of_tables("vehicle");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].integer("id", std::nullopt, 1, 2), 1);
  EXPECT_EQ(entries[1].integer("id", std::nullopt, 1, 2), 2);
  EXPECT_EQ(entries[0].line(), 1);
  EXPECT_EQ(entries[1].line(), 4);
  EXPECT_EQ(entries[1].key_path("mass"), "vehicle[1].mass");
  EXPECT_EQ(scenario_error_of([&] { entries[1].number("mass", std::nullopt, NumberRange::positive()); }),
            "t.toml:6: vehicle[1].mass = -1 is invalid: expected a finite number > 0");
}

TEST(TomlTable, ArrayOfTablesOfWrongType) {
  Doc doc("scalar = 1\nnumbers = [1, 2]\n\n[single]\nid = 1\n");
  TomlTable top = doc.top();
  EXPECT_EQ(scenario_error_of([&] { top.array_of_tables("scalar"); }),
            "t.toml:1: scalar = 1 is invalid: expected an array of tables [[scalar]]");
  EXPECT_THAT(scenario_error_of([&] { top.array_of_tables("numbers"); }),
              HasSubstr("expected an array of tables [[numbers]]"));
  EXPECT_THAT(scenario_error_of([&] { top.array_of_tables("single"); }),
              HasSubstr("single = {table} is invalid: expected an array of tables [[single]]"));
}

TEST(TomlTable, FailAndFailValueFormats) {
  Doc doc("[world]\nx = 2\n");
  std::optional<TomlTable> world = doc.top().table("world");
  ASSERT_TRUE(world.has_value());
  EXPECT_EQ(scenario_error_of([&] { world->fail("x", "something is wrong"); }),
            "t.toml:2: world.x: something is wrong");
  EXPECT_EQ(scenario_error_of([&] { world->fail_value("x", "an odd number"); }),
            "t.toml:2: world.x = 2 is invalid: expected an odd number");
  EXPECT_EQ(scenario_error_of([&] { world->fail_value("y", "a value"); }),
            "t.toml:1: world.y = (missing) is invalid: expected a value");
}

// ---------------------------------------------------------------- TomlTable: unknown keys

TEST(TomlTable, UnknownKeyWithSuggestion) {
  Doc doc("[vehicle]\nid = 1\nmass = 2.0\ncable_lenght = 1.2\n");
  std::optional<TomlTable> v = doc.top().table("vehicle");
  ASSERT_TRUE(v.has_value());
  v->integer("id", std::nullopt, 1, 2);
  v->number("mass", std::nullopt, NumberRange::positive());
  v->number("cable_length", 1.0, NumberRange::positive());
  EXPECT_EQ(scenario_error_of([&] { v->reject_unknown_keys(); }),
            "t.toml:4: unknown key vehicle.cable_lenght in [vehicle]; did you mean 'cable_length'?");
}

TEST(TomlTable, UnknownKeyWithoutSuggestionListsValidKeys) {
  Doc doc("[vehicle]\nid = 1\nmass = 2.0\n\ncolour = \"red\"\n");
  std::optional<TomlTable> v = doc.top().table("vehicle");
  ASSERT_TRUE(v.has_value());
  v->integer("id", std::nullopt, 1, 2);
  v->number("mass", std::nullopt, NumberRange::positive());
  v->number("cable_length", 1.0, NumberRange::positive());  // absent keys that were asked for are valid too
  EXPECT_EQ(scenario_error_of([&] { v->reject_unknown_keys(); }),
            "t.toml:5: unknown key vehicle.colour in [vehicle]; valid keys here: cable_length, id, mass");
}

TEST(TomlTable, UnknownKeyAtTopLevel) {
  Doc doc("world = 1\ntitle = \"x\"\n");
  TomlTable top = doc.top();
  top.accept("world");
  EXPECT_EQ(scenario_error_of([&] { top.reject_unknown_keys(); }),
            "t.toml:2: unknown key title in [top level]; valid keys here: world");
}

TEST(TomlTable, UnknownKeyInArrayEntry) {
  Doc doc("[[vehicle]]\nid = 1\nmas = 2\n");
  std::vector<TomlTable> entries = doc.top().array_of_tables("vehicle");
  ASSERT_EQ(entries.size(), 1u);
  entries[0].integer("id", std::nullopt, 1, 2);
  entries[0].number("mass", 1.0, NumberRange::positive());
  EXPECT_EQ(scenario_error_of([&] { entries[0].reject_unknown_keys(); }),
            "t.toml:3: unknown key vehicle[0].mas in [vehicle[0]]; did you mean 'mass'?");
}

TEST(TomlTable, AcceptMarksAKeyKnownButHasDoesNot) {
  Doc doc("a = 1\nb = 2\n");
  {
    TomlTable t = doc.top();
    t.accept("a");
    t.accept("b");
    EXPECT_NO_THROW(t.reject_unknown_keys());
  }
  {
    TomlTable t = doc.top();
    t.accept("a");
    EXPECT_TRUE(t.has("b"));  // has() is a query, not a read
    EXPECT_THAT(scenario_error_of([&] { t.reject_unknown_keys(); }),
                HasSubstr("t.toml:2: unknown key b in [top level]"));
  }
  {
    TomlTable t = doc.top();
    EXPECT_THAT(scenario_error_of([&] { t.reject_unknown_keys(); }), HasSubstr("unknown key a"));
    EXPECT_THAT(scenario_error_of([&] { t.reject_unknown_keys(); }), Not(HasSubstr("did you mean")));
  }
}

}  // namespace
}  // namespace barsim
