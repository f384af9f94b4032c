// The plant's admission of commands: each rule rejects with a reason that
// names the vehicle and the value, and a command that passes every rule is
// admitted, in lockstep and in realtime.
#include "runtime/protocol/command_admission.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "tests/unit/support/test_models.hpp"

namespace barsim::dds {
namespace {

const VehicleRoster::Agent kOwner{11, "11@a"}, kStranger{22, "22@b"};

class CommandAdmissionTest : public ::testing::Test {
 protected:
  CommandAdmissionTest() {
    roster_.ready(1, kOwner);
    roster_.ready(2, VehicleRoster::Agent{12, "12@a"});
  }
  /// A command of vehicle 1's owner for step k, with a hovering thrust.
  static CommandSample good(std::int64_t k) {
    CommandSample c{1, k, kOwner.incarnation, {}};
    c.command.thrust = c.command.u = Vector3(0.0, 0.0, 30.0);
    c.command.r = c.command.r_next = Vector3::UnitZ();
    return c;
  }
  std::optional<std::string> lockstep(const CommandSample& c, std::int64_t k) const {
    return CommandAdmission(model_, ClockMode::kLockstep, 10.0).reason_to_reject(c, 1, roster_, k, std::nullopt);
  }

  Model model_ = test::experiment_model();
  VehicleRoster roster_;
};

TEST_F(CommandAdmissionTest, AdmitsTheOwnersFiniteAnswerToTheCurrentState) {
  EXPECT_EQ(lockstep(good(5), 5), std::nullopt);
}

TEST_F(CommandAdmissionTest, RejectsAnUnknownVehicle) {
  CommandSample c = good(5);
  c.vehicle_id = 7;
  EXPECT_EQ(lockstep(c, 5), "unknown vehicle id: 7 (expected 1 or 2)");
  c.vehicle_id = 0;
  EXPECT_NE(lockstep(c, 5), std::nullopt);
}

TEST_F(CommandAdmissionTest, RejectsACommandOnAnotherVehiclesTopic) {
  CommandSample c = good(5);
  c.vehicle_id = 2;  // on vehicle 1's topic: DDS Security lets agent 1 write only there
  EXPECT_EQ(CommandAdmission(model_, ClockMode::kLockstep, 10.0).reason_to_reject(c, 1, roster_, 5, std::nullopt),
            "on another vehicle's topic: vehicle 2's command on barsim/command/1 (expected vehicle 1's)");
}

TEST_F(CommandAdmissionTest, RejectsAStrangerAndAnyoneForAnUnassignedVehicle) {
  CommandSample c = good(5);
  c.incarnation = kStranger.incarnation;
  EXPECT_EQ(lockstep(c, 5),
            "not from the assigned agent: vehicle 1's command from incarnation 22 (vehicle assigned to another agent)");
  roster_.left(1, kOwner.incarnation, false);  // lost: nobody owns it
  EXPECT_EQ(lockstep(good(5), 5),
            "not from the assigned agent: vehicle 1's command from incarnation 11 (vehicle unassigned)");
}

TEST_F(CommandAdmissionTest, RejectsANonFiniteValueInAnyField) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (int field = 0; field < 6; ++field) {
    CommandSample c = good(5);
    VehicleCommand& m = c.command;
    switch (field) {
      case 0:
        m.u.x() = nan;
        break;
      case 1:
        m.thrust.z() = inf;
        break;
      case 2:
        m.r.y() = nan;
        break;
      case 3:
        m.xi = -inf;
        break;
      case 4:
        m.r_next.x() = nan;
        break;
      default:
        m.xi_next = nan;
        break;
    }
    EXPECT_EQ(lockstep(c, 5), "non-finite values: vehicle 1's command for step 5") << "field " << field;
  }
}

TEST_F(CommandAdmissionTest, RejectsAThrustAboveTheFactorTimesTheWeightsOnly) {
  const CommandAdmission admission(model_, ClockMode::kLockstep, 10.0);
  const double limit = 10.0 * (model_.m_vehicle(0) + model_.m()) * model_.g();
  EXPECT_DOUBLE_EQ(admission.thrust_limit(0), limit);
  CommandSample c = good(5);
  c.command.thrust = Vector3(0.0, 0.0, limit);
  EXPECT_EQ(admission.reason_to_reject(c, 1, roster_, 5, std::nullopt), std::nullopt)
      << "the limit itself is plausible";
  c.command.thrust = Vector3(0.0, 0.0, std::nextafter(limit, 2 * limit));
  const auto reason = admission.reason_to_reject(c, 1, roster_, 5, std::nullopt);
  ASSERT_TRUE(reason.has_value());
  EXPECT_EQ(reason->rfind("implausibly large thrust: vehicle 1's |thrust| = ", 0), 0u) << *reason;
}

TEST_F(CommandAdmissionTest, LockstepTakesOnlyTheAnswerToTheCurrentState) {
  EXPECT_EQ(lockstep(good(4), 5), "wrong step: vehicle 1's command for step 4 while the plant is at step 5");
  EXPECT_EQ(lockstep(good(6), 5), "wrong step: vehicle 1's command for step 6 while the plant is at step 5");
}

TEST_F(CommandAdmissionTest, RealtimeTakesANewerCommandButNoneFromTheFuture) {
  const CommandAdmission realtime(model_, ClockMode::kRealtime, 10.0);
  EXPECT_EQ(realtime.reason_to_reject(good(3), 1, roster_, 5, std::nullopt), std::nullopt) << "late but the newest";
  EXPECT_EQ(realtime.reason_to_reject(good(4), 1, roster_, 5, 3), std::nullopt);
  EXPECT_NE(realtime.reason_to_reject(good(3), 1, roster_, 5, 3), std::nullopt) << "not newer than the one held";
  EXPECT_NE(realtime.reason_to_reject(good(2), 1, roster_, 5, 3), std::nullopt);
  EXPECT_EQ(realtime.reason_to_reject(good(6), 1, roster_, 5, std::nullopt),
            "wrong step: vehicle 1's command for step 6 while the plant is at step 5");
}

}  // namespace
}  // namespace barsim::dds
