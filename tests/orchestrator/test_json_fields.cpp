// The one JSON reader (contract/json_fields.hpp): every problem of a document is collected
// with its path, null stands for a key left out, a value that is not an object is one problem
// and not one per key it lacks, and checks that combine fields skip fields already refused.
#include <gtest/gtest.h>

#include "contract/json_fields.hpp"
#include "contract/worker_errors.hpp"

namespace jamlab {
namespace {

using nlohmann::json;

TEST(JsonFields, EveryProblemIsCollectedWithItsPath) {
  const json doc = {{"a", -1}, {"b", "x"}, {"inner", {{"c", 2.5}, {"d", true}}}, {"e", 1}};
  JsonFields f(doc);
  EXPECT_EQ(f.number("a", std::nullopt, Range::positive()), 0.0);  // neutral value, recorded
  f.number("b", 1.0, Range{});
  JsonFields inner = f.object("inner");
  inner.integer("c", 0, 0, 10);
  inner.finish();
  f.text("missing", std::nullopt);
  f.finish();
  EXPECT_EQ(f.messages(),
            (std::vector<std::string>{
                "a: must lie in (0, inf), got -1", "b: must be a number, got \"x\"",
                "inner.c: must be an integer, got 2.5",
                "inner.d: unknown field (value true; known here: c)", "missing: is required",
                "e: unknown field (value 1; known here: a, b, inner, missing)"}));
  try {
    f.throw_if_failed();
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "a");
    EXPECT_NE(std::string(e.what()).find("; e: unknown field"), std::string::npos) << e.what();
  }
}

TEST(JsonFields, NullIsALeftOutKey) {
  const json doc = {{"n", nullptr}, {"list", nullptr}, {"obj", nullptr}};
  JsonFields f(doc);
  EXPECT_EQ(f.integer("n", 7, 0, 10), 7);
  EXPECT_TRUE(f.number_list("list", Range{}).empty());
  EXPECT_TRUE(f.object("obj").value().empty());
  EXPECT_FALSE(f.maybe_number("n", Range{}).has_value());
  f.number("n", std::nullopt, Range{});  // without a fallback, null is as missing as absent
  f.finish();
  EXPECT_EQ(f.messages(), std::vector<std::string>{"n: is required"});
}

TEST(JsonFields, ANonObjectIsOneProblemNotOnePerMissingKey) {
  const json doc = {{"scene", 5}};
  JsonFields f(doc);
  JsonFields scene = f.object("scene");
  scene.integer("n", std::nullopt, 1, 100);
  scene.number("radius", std::nullopt, Range::positive());
  scene.finish();
  EXPECT_EQ(f.messages(), std::vector<std::string>{"scene: must be a JSON object, got 5"});
  JsonFields root(json::array(), "", "study");
  EXPECT_EQ(root.messages(), std::vector<std::string>{"study: must be a JSON object, got []"});
}

TEST(JsonFields, ListElementsAreNamedByIndex) {
  const json doc = {{"r", {1.0, -2.0, "x", nullptr}}, {"s", {"a", 3}}, {"o", {json::object(), 4}}};
  JsonFields f(doc);
  EXPECT_EQ(f.number_list("r", Range::positive()), std::vector<double>{1.0});
  EXPECT_EQ(f.text_list("s"), std::vector<std::string>{"a"});
  EXPECT_EQ(f.object_list("o").size(), 1u);
  EXPECT_EQ(f.messages(),
            (std::vector<std::string>{"r[1]: must lie in (0, inf), got -2.0",
                                      "r[2]: must be a number, got \"x\"", "r[3]: must be a number",
                                      "s[1]: must be a string, got 3",
                                      "o[1]: must be a JSON object, got 4"}));
  EXPECT_TRUE(f.has_problem("r"));
  EXPECT_FALSE(f.has_problem("s[0]"));
  EXPECT_FALSE(f.has_problem("o[1]x"));
}

TEST(JsonFields, IntegersAcceptWholeFloatsAndNameTheirRange) {
  const json doc = {{"a", 4.0}, {"b", 18446744073709551615ULL}, {"c", 11}};
  JsonFields f(doc);
  EXPECT_EQ(f.integer("a", std::nullopt, 0, 10), 4);
  f.integer("b", 0, 0, 10);
  f.maybe_integer("c", 1, std::numeric_limits<long long>::max());
  f.integer("c", 0, 0, 10);
  EXPECT_EQ(f.messages(),
            (std::vector<std::string>{"b: must lie in [0, 10], got 18446744073709551615",
                                      "c: must lie in [0, 10], got 11"}));
}

TEST(JsonFields, ChoicesAndInfinity) {
  const json doc = {{"law", "lj"}, {"mu", "infinity"}, {"nu", "lots"}};
  JsonFields f(doc);
  EXPECT_EQ(f.choice("law", "hertz", {"hertz", "linear"}), "hertz");
  EXPECT_TRUE(std::isinf(f.number_or_infinity("mu", 0.0, 0)));
  EXPECT_EQ(f.number_or_infinity("nu", 0.3, 0), 0.3);
  EXPECT_EQ(f.messages(),
            (std::vector<std::string>{"law: must be one of hertz, linear, got \"lj\"",
                                      "nu: must be a number or \"infinity\", got \"lots\""}));
}

}  // namespace
}  // namespace jamlab
