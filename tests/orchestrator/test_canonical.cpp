#include <gtest/gtest.h>

#include "study/job_builder.hpp"
#include "study/study_parser.hpp"
#include "util/canonical_json.hpp"
#include "util/sha256.hpp"

namespace jamlab::orch {
namespace {

using nlohmann::json;

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(std::string(1000, 'a')).substr(0, 16), "41edece42d63e8d9");
}

TEST(CanonicalJson, KeyOrderDoesNotMatter) {
  json a = json::parse(R"({"scene": {"n": 100, "friction": 0.3}, "protocol": {"rate": 1}})");
  json b = json::parse(R"({"protocol": {"rate": 1}, "scene": {"friction": 0.3, "n": 100}})");
  EXPECT_EQ(canonical_dump(a), canonical_dump(b));
  EXPECT_EQ(canonical_hash(a), canonical_hash(b));
}

TEST(CanonicalJson, IntegralFloatsEqualIntegers) {
  EXPECT_EQ(canonical_hash(json::parse(R"({"n": 4})")),
            canonical_hash(json::parse(R"({"n": 4.0})")));
  EXPECT_EQ(canonical_hash(json::parse(R"({"x": [1, 2.0e0]})")),
            canonical_hash(json::parse(R"({"x": [1.0, 2]})")));
  EXPECT_EQ(canonical_dump(json::parse("-0.0")), "0");
  EXPECT_NE(canonical_hash(json::parse(R"({"n": 4})")),
            canonical_hash(json::parse(R"({"n": 4.5})")));
  EXPECT_NE(canonical_hash(json::parse(R"({"n": 4})")),
            canonical_hash(json::parse(R"({"n": "4"})")));
}

TEST(CanonicalJson, ArrayOrderMatters) {
  EXPECT_NE(canonical_hash(json::parse("[1, 2]")), canonical_hash(json::parse("[2, 1]")));
}

TEST(Seeds, DeterministicDistinctAndInRange) {
  auto a = derive_seed(1, "abc"), b = derive_seed(1, "abc"), c = derive_seed(2, "abc"),
       d = derive_seed(1, "abd");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, d);
  EXPECT_NE(derive_seed(1, "abc", 1), a);
  for (int i = 0; i < 100; ++i) {
    auto s = derive_seed(i, "h");
    EXPECT_GE(s, 1);
    EXPECT_LT(s, 2147483647);
  }
}

Study tiny_study() {
  return parse_study(json::parse(R"({
    "name": "t", "seed": 3,
    "base": {"scene": {"n": 10}, "protocol": {"rate": 1}},
    "stages": [{"name": "g", "kind": "grid", "axes": {"protocol.phi": [0.6, 0.61]}}]})"));
}

TEST(JobBuilder, SeedDependsOnHistoryNotPhi) {
  Study s = tiny_study();
  auto h1 = make_history(s, json{{"protocol.phi", 0.6}});
  auto h2 = make_history(s, json{{"protocol.phi", 0.61}});
  EXPECT_EQ(h1.spec["scene"]["seed"], h2.spec["scene"]["seed"]);
  EXPECT_EQ(h1.hash, h2.hash);
  EXPECT_NE(canonical_hash(job_at_phi(h1.spec, 0.6)), canonical_hash(job_at_phi(h2.spec, 0.61)));
  auto h3 = make_history(s, json{{"protocol.rate", 2}});
  EXPECT_NE(h1.spec["scene"]["seed"], h3.spec["scene"]["seed"]);
}

TEST(JobBuilder, ExplicitSeedWins) {
  Study s = tiny_study();
  auto h = make_history(s, json{{"scene.seed", 42}});
  EXPECT_EQ(h.spec["scene"]["seed"], 42);
}

TEST(JobBuilder, SameJobWrittenDifferentlyHashesTheSame) {
  Study s = tiny_study();
  auto a = job_at_phi(make_history(s, json{{"protocol.rate", 1.0}}).spec, 0.6);
  auto b = job_at_phi(make_history(s, json{{"protocol.rate", 1}}).spec, 0.6);
  EXPECT_EQ(canonical_hash(a), canonical_hash(b));
}

}  // namespace
}  // namespace jamlab::orch
