#include "core/model/parameters.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <limits>

#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

using ::testing::HasSubstr;

ModelParameters valid() { return test::experiment_model().parameters(); }

std::string error_of(const ModelParameters& p) {
  try {
    Model m(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Parameters, ValidParametersAreKeptAsGiven) {
  const Model m(valid());
  EXPECT_DOUBLE_EQ(m.m(), 1.48);
  EXPECT_DOUBLE_EQ(m.J(), 0.28 * 4.0 / 12.0 + 1.2);
  EXPECT_DOUBLE_EQ(m.m_vehicle(1), 3.53);
  EXPECT_DOUBLE_EQ(m.l(0), 1.45);
  EXPECT_DOUBLE_EQ(m.d(1), -1.0);
}

TEST(Parameters, RejectsNonPositiveMassesLengthsAndInertia) {
  ModelParameters p = valid();
  p.bar.mass = -1.0;
  EXPECT_THAT(error_of(p), HasSubstr("world.bar.mass = -1 is invalid: expected a finite number > 0"));
  p = valid();
  p.bar.inertia = 0.0;
  EXPECT_THAT(error_of(p), HasSubstr("world.bar.inertia = 0"));
  p = valid();
  p.vehicle[1].mass = 0.0;
  EXPECT_THAT(error_of(p), HasSubstr("world.vehicle[1].mass = 0"));
  p = valid();
  p.vehicle[0].cable_length = -0.5;
  EXPECT_THAT(error_of(p), HasSubstr("world.vehicle[0].cable_length = -0.5"));
}

TEST(Parameters, RejectsNonFiniteNumbers) {
  ModelParameters p = valid();
  p.vehicle[0].attachment = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_of(p), HasSubstr("world.vehicle[0].attachment = nan is invalid: expected a finite number"));
  p = valid();
  p.g = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_of(p), HasSubstr("world.g = inf"));
}

TEST(Parameters, RejectsAttachmentsOfTheSameSign) {
  ModelParameters p = valid();
  p.vehicle[1].attachment = 0.5;
  EXPECT_THAT(error_of(p), HasSubstr("d1 = 1 and d2 = 0.5 are invalid: expected opposite signs"));
  p.vehicle[1].attachment = 0.0;
  EXPECT_THAT(error_of(p), HasSubstr("opposite signs"));
}

TEST(Parameters, RequiresVehicleIdsOneAndTwo) {
  ModelParameters p = valid();
  p.vehicle[1].id = 7;
  EXPECT_THAT(error_of(p), HasSubstr("world.vehicle[1].id = 7 is invalid: expected vehicle ids 1 and 2"));
  EXPECT_EQ(Model::index_of_id(2), 1);
  EXPECT_THROW(Model::index_of_id(3), std::invalid_argument);
}

}  // namespace
}  // namespace barsim
