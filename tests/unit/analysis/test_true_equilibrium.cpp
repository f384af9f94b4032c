// The true closed loop when the controllers' belief is wrong: its
// equilibrium solves the world's field under the believed laws, the
// simulated loop settles there, and a right belief changes nothing.
#include "core/analysis/true_equilibrium.hpp"

#include "core/analysis/stability_report.hpp"
#include "core/control/integral_equilibrium.hpp"
#include "core/model/constraints.hpp"
#include "core/run/closed_loop.hpp"
#include "tests/unit/scenario/scenario_text.hpp"

namespace barsim {
namespace {

using namespace barsim::test;

/// Vehicle 2's controller believes its cable 5 cm shorter and the bar 0.2 kg lighter.
const std::string kWrongBelief =
    "[control.believed]\n"
    "bar_mass = 1.28\n"
    "[[control.believed.vehicle]]\n"
    "id = 2\n"
    "cable_length = 1.15\n";

SystemState believed_guess(const Scenario& s, const PoseSetpoint& sp) {
  return equilibrium_state(s.model, sp, equilibrium_integrators(s.model, s.control.vehicles));
}

TEST(TrueEquilibrium, SolvesTheWorldsFieldUnderTheBelievedLaws) {
  const Scenario s = parse(minimal() + kWrongBelief);
  const PoseSetpoint sp = s.setpoints.front().setpoint;
  const ClosedLoopLaw law(s.believed, s.control.vehicles, sp);
  const SystemState guess = believed_guess(s, sp);
  EXPECT_GT(closed_loop_field<double>(s.model, law, guess).x.cwiseAbs().maxCoeff(), 1e-3)
      << "the believed equilibrium is not the true loop's";
  const SystemState z = true_equilibrium(s.model, law, guess);
  EXPECT_LT(closed_loop_field<double>(s.model, law, z).x.cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT(constraints<double>(s.model, z).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_GT((z.p() - sp.p_W).norm(), 0.01) << "a 5 cm error in a cable moves the bar";
}

TEST(TrueEquilibrium, ARightBeliefIsAlreadyThere) {
  const Scenario s = parse(minimal());
  const PoseSetpoint sp = s.setpoints.front().setpoint;
  const ClosedLoopLaw law(s.believed, s.control.vehicles, sp);
  const SystemState guess = believed_guess(s, sp);
  EXPECT_LT((true_equilibrium(s.model, law, guess).x - guess.x).cwiseAbs().maxCoeff(), 1e-12);
  const EquilibriumStability e = analyze_equilibrium(s.model, s.believed, s.control.vehicles, sp, s.analysis_lambda);
  EXPECT_EQ(e.bar_offset, 0.0);
  EXPECT_EQ(e.yaw_offset, 0.0);
}

TEST(TrueEquilibrium, TheSimulatedTrueLoopSettlesWhereTheAnalysisSays) {
  const Scenario s = parse(minimal() + kWrongBelief + "[simulation]\ncontrol_period = 0.01\nduration = 200.0\n");
  const PoseSetpoint sp = s.setpoints.front().setpoint;
  const EquilibriumStability e = analyze_equilibrium(s.model, s.believed, s.control.vehicles, sp, s.analysis_lambda);
  ASSERT_TRUE(e.hurwitz);
  const SystemState z =
      true_equilibrium(s.model, ClosedLoopLaw(s.believed, s.control.vehicles, sp), believed_guess(s, sp));
  MechanicalState last;
  ClosedLoopSimulation sim(s);
  ASSERT_FALSE(sim.run([&](const StepRecord& r) { last = r.x; }).has_value());
  EXPECT_NEAR((last.p() - z.p()).norm(), 0.0, 1e-5);
  EXPECT_NEAR((last.p() - sp.p_W).norm(), e.bar_offset, 1e-5);
  EXPECT_NEAR(std::atan2(last.n()(1), last.n()(0)) - sp.yaw, e.yaw_offset, 1e-5);
}

}  // namespace
}  // namespace barsim
