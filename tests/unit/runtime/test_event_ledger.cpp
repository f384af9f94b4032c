// Events from the wire: numbered once, within the limits every process
// applies, equal to this process's scenario; a refused event the run needs.
#include "runtime/protocol/event_ledger.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace barsim::dds {
namespace {

SetpointEvent setpoint(std::uint32_t sequence, double time, Vector3 p) {
  SetpointEvent e;
  e.sequence = sequence;
  e.time = time;
  e.setpoint.p_W = p;
  return e;
}

TEST(EventLedger, AdmitsEachNumberOfTheRunOnce) {
  EventLedger ledger("setpoint", 2);
  EXPECT_EQ(ledger.admit(3).value_or(""), "setpoint number 3 is not in this run (expected 1 to 2)");
  EXPECT_EQ(ledger.admit(0).value_or(""), "setpoint number 0 is not in this run (expected 1 to 2)");
  EXPECT_FALSE(ledger.admit(2));
  EXPECT_EQ(ledger.admit(2).value_or(""), "setpoint number 2 was already received");
  EXPECT_FALSE(ledger.holds_first(2));
  EXPECT_EQ(ledger.first_missing(2), 1u);
  EXPECT_FALSE(ledger.admit(1));
  EXPECT_TRUE(ledger.holds_first(2));
}

TEST(EventLedger, SaysWhenTheEventTheRunWaitsForWasRefused) {
  EventLedger ledger("disturbance", 3);
  ledger.admit(1);
  ledger.refused(2, "non-finite values");
  EXPECT_FALSE(ledger.blocking_refusal(1)) << "the run needs only the first";
  EXPECT_EQ(ledger.blocking_refusal(3).value_or(""), "disturbance 2 was refused: non-finite values");
  ledger.admit(2);  // the supervisor's own, after a stray one
  EXPECT_FALSE(ledger.blocking_refusal(3)) << "3 was not refused: it may still come";
}

TEST(EventIntake, HoldsOnlyEventsWithinTheLimitsNumberedRightAndAsTheScenarioSays) {
  const std::vector<SetpointEvent> scenario{setpoint(1, 0.0, Vector3(0, 0, 1)), setpoint(2, 5.0, Vector3(1, 0, 1))};
  EventIntake<SetpointEvent> intake("setpoint", scenario, 10.0);
  EXPECT_EQ(intake.admit(setpoint(2, 5.0, Vector3(1500, 0, 1))).value_or(""),
            "position 1500 m from the origin (expected within 1000 m)");
  EXPECT_EQ(intake.admit(setpoint(2, 50.0, Vector3(1, 0, 1))).value_or(""),
            "time 50 s (expected a time within the run, 0 to 10 s)");
  EXPECT_EQ(intake.admit(setpoint(2, 5.0, Vector3(0.9, 0, 1))).value_or(""),
            "it differs from this process's scenario: position (0.9, 0, 1) instead of (1, 0, 1)");
  EXPECT_FALSE(intake.ledger().blocking_refusal(2)) << "number 1, the first missing, never came: it may still";
  EXPECT_FALSE(intake.admit(scenario[0]));
  EXPECT_EQ(
      intake.ledger().blocking_refusal(2).value_or(""),
      "setpoint 2 was refused: it differs from this process's scenario: position (0.9, 0, 1) instead of (1, 0, 1)");
  EXPECT_FALSE(intake.admit(scenario[1]));
  EXPECT_TRUE(intake.ledger().holds_first(2));
  EXPECT_EQ(intake.admit(scenario[1]).value_or(""), "setpoint number 2 was already received");
}

TEST(NeededRefusal, GivesUpOnlyAfterTheGrace) {
  NeededRefusal needed;
  EXPECT_FALSE(needed.check("setpoint 2 was refused: x"));
  std::this_thread::sleep_for(NeededRefusal::kGrace + std::chrono::milliseconds(20));
  EXPECT_EQ(needed.check("setpoint 2 was refused: x").value_or(""), "setpoint 2 was refused: x");
  EXPECT_FALSE(needed.check(std::nullopt)) << "the event came after all";
  EXPECT_FALSE(needed.check("setpoint 2 was refused: x")) << "a new refusal waits the grace again";
}

}  // namespace
}  // namespace barsim::dds
