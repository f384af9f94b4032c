#include "core/model/state.hpp"

#include <gtest/gtest.h>

namespace barsim {
namespace {

TEST(State, AccessorsFollowThePaperOrder) {
  SystemState z;
  for (int k = 0; k < 32; ++k) z.x(k) = k;
  EXPECT_EQ(z.p(), Vector3(0, 1, 2));
  EXPECT_EQ(z.n(), Vector3(3, 4, 5));
  EXPECT_EQ(z.p_vehicle(0), Vector3(6, 7, 8));
  EXPECT_EQ(z.p_vehicle(1), Vector3(9, 10, 11));
  EXPECT_EQ(z.v(), Vector3(12, 13, 14));
  EXPECT_EQ(z.w(), Vector3(15, 16, 17));
  EXPECT_EQ(z.v_vehicle(0), Vector3(18, 19, 20));
  EXPECT_EQ(z.v_vehicle(1), Vector3(21, 22, 23));
  EXPECT_EQ(z.r(0), Vector3(24, 25, 26));
  EXPECT_EQ(z.r(1), Vector3(27, 28, 29));
  EXPECT_EQ(z.xi(0), 30);
  EXPECT_EQ(z.xi(1), 31);
}

TEST(State, WritesGoThroughTheAccessors) {
  SystemState z;
  z.w() = Vector3(1, 2, 3);
  z.xi(1) = 4.5;
  EXPECT_EQ(z.x(16), 2);
  EXPECT_EQ(z.x(31), 4.5);
}

TEST(State, AssembleAndSplitRoundTrip) {
  MechanicalState x;
  for (int k = 0; k < 24; ++k) x.x(k) = 0.5 * k;
  const SystemState z = assemble_state<double>(x, {Vector3(1, 0, 0), Vector3(0, 1, 0)}, {2.0, 3.0});
  EXPECT_EQ(z.mechanical().x, x.x);
  EXPECT_EQ(z.r(1), Vector3(0, 1, 0));
  EXPECT_EQ(z.xi(0), 2.0);
}

TEST(State, NamesMatchTheLayout) {
  const auto& names = state_names();
  EXPECT_EQ(names[0], "p_x");
  EXPECT_EQ(names[5], "n_z");
  EXPECT_EQ(names[15], "w_x");
  EXPECT_EQ(names[23], "v2_z");
  EXPECT_EQ(names[29], "r2_z");
  EXPECT_EQ(names[30], "xi1");
  EXPECT_EQ(names[31], "xi2");
}

}  // namespace
}  // namespace barsim
