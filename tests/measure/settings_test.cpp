#include <gtest/gtest.h>

#include "contract/worker_errors.hpp"
#include "measure/measure_settings.hpp"

namespace jamlab::measure {
namespace {

using nlohmann::json;

// Expects InputError naming `field`, with the offending value in the message.
void expect_rejected(const json& block, const std::string& field, const std::string& value) {
  try {
    parse_measure_settings(block);
    ADD_FAILURE() << "accepted " << block.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_NE(std::string(e.what()).find(value), std::string::npos) << e.what();
  }
}

TEST(MeasureSettings, DefaultsForNullAndEmpty) {
  const MeasureSettings d = parse_measure_settings(nullptr);
  EXPECT_EQ(d.forces.linear_bins, 50);
  EXPECT_EQ(d.forces.log_bins, 40);
  EXPECT_FALSE(d.forces.linear_max.has_value());
  EXPECT_EQ(d.plasticity_bins, 50);
  EXPECT_EQ(d.sliding_tolerance, 1e-6);
  EXPECT_EQ(d.rdf_rmax, 5.0);
  EXPECT_EQ(d.rdf_dr, 0.01);
  EXPECT_TRUE(d.rattler_removal);
  EXPECT_FALSE(d.per_particle_stress);
  EXPECT_EQ(to_json(parse_measure_settings(json::object())), to_json(d));
}

TEST(MeasureSettings, ReadsEveryField) {
  const json block = {{"forces",
                       {{"linear_bins", 20},
                        {"linear_max", 6},
                        {"log_bins", 30},
                        {"log_min", 1e-3},
                        {"log_max", 10.0}}},
                      {"plasticity", {{"bins", 25}, {"sliding_tolerance", 1e-8}}},
                      {"rdf", {{"rmax", 3.0}, {"dr", 0.005}}},
                      {"coordination", {{"rattler_removal", false}}},
                      {"stress", {{"per_particle", true}}}};
  const MeasureSettings s = parse_measure_settings(block);
  EXPECT_EQ(s.forces.linear_bins, 20);
  EXPECT_EQ(*s.forces.linear_max, 6.0);
  EXPECT_EQ(*s.forces.log_min, 1e-3);
  EXPECT_EQ(s.plasticity_bins, 25);
  EXPECT_EQ(s.sliding_tolerance, 1e-8);
  EXPECT_EQ(s.rdf_dr, 0.005);
  EXPECT_FALSE(s.rattler_removal);
  EXPECT_TRUE(s.per_particle_stress);
  // to_json writes what parse reads.
  EXPECT_EQ(to_json(parse_measure_settings(to_json(s))), to_json(s));
  EXPECT_EQ(to_json(s), block);
}

TEST(MeasureSettings, ErrorsNameTheFieldAndValue) {
  expect_rejected({{"bins", 3}}, "measure.bins", "3");
  expect_rejected({{"forces", {{"linear_bins", 0}}}}, "measure.forces.linear_bins", "0");
  expect_rejected({{"forces", {{"linear_bins", 2.5}}}}, "measure.forces.linear_bins", "2.5");
  expect_rejected({{"forces", {{"log_min", -1}}}}, "measure.forces.log_min", "-1");
  expect_rejected({{"forces", {{"log_min", 2}, {"log_max", 1}}}}, "measure.forces.log_max", "1");
  expect_rejected({{"forces", {{"lin_bins", 10}}}}, "measure.forces.lin_bins", "10");
  expect_rejected({{"forces", 5}}, "measure.forces", "5");
  expect_rejected({{"rdf", {{"dr", 0}}}}, "measure.rdf.dr", "0");
  expect_rejected({{"rdf", {{"dr", 1e-9}}}}, "measure.rdf.dr", "1e-09");
  expect_rejected({{"rdf", {{"rmax", "big"}}}}, "measure.rdf.rmax", "\"big\"");
  expect_rejected({{"plasticity", {{"sliding_tolerance", 0.7}}}},
                  "measure.plasticity.sliding_tolerance", "0.7");
  expect_rejected({{"coordination", {{"rattler_removal", 1}}}},
                  "measure.coordination.rattler_removal", "1");
  expect_rejected(json::array({1}), "measure", "[1]");
}

TEST(MeasureSettings, NullClearsAnOptionalBound) {
  const MeasureSettings s = parse_measure_settings({{"forces", {{"linear_max", nullptr}}}});
  EXPECT_FALSE(s.forces.linear_max.has_value());
}

}  // namespace
}  // namespace jamlab::measure
