// barsim's message types: a trajectory row from two samples, a vehicle's
// description, and the names the recorder writes.
#include "runtime/protocol/messages.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "core/model/equilibrium.hpp"
#include "runtime/protocol/vehicle_description.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim::dds {
namespace {

TEST(Messages, RecordPairsAStateWithTheCommandsHeldOverIt) {
  PlantSample state, next;
  state.step = 7;
  state.t = 0.07;
  state.tension = {10.0, 11.0};
  next.held[0].command.u = Vector3(1, 2, 3);
  next.held[1].command.xi = -4.5;
  state.cables.taut = {false, true};
  state.cables.impulse = {0.0, 0.5};
  state.cables.event_count = 1;
  next.cables.event_count = 2;  // the step after: not this row's
  const StepRecord r = step_record(state, next);
  EXPECT_EQ(r.step, 7);
  EXPECT_EQ(r.cables.taut, state.cables.taut) << "the cables at t_k and in the step that ended there";
  EXPECT_EQ(r.cables.impulse[1], 0.5);
  EXPECT_EQ(r.cables.event_count, 1);
  EXPECT_EQ(r.t, 0.07);
  EXPECT_EQ(r.command[0].u, Vector3(1, 2, 3));
  EXPECT_EQ(r.command[1].xi, -4.5);
  EXPECT_EQ(r.tension[1], 11.0);
}

TEST(Messages, AVehicleDescriptionSaysItsHoverThrustAndWhichLawFliesIt) {
  const Model model = test::experiment_model();
  const auto controllers = test::designed_controllers(model, test::paper_base_gains());
  VehicleDescription d = vehicle_description(model, 1, controllers[1], "1@host");
  EXPECT_EQ(d.vehicle_id, 2);
  EXPECT_EQ(d.mass, model.m_vehicle(1));
  EXPECT_EQ(d.hover_thrust, equilibrium_input(model, 1));  // companion eq. 24
  EXPECT_EQ(law_of(d, controllers[1]), VehicleLaw::kBarsim);
  EXPECT_EQ(law_of(d, controllers[0]), VehicleLaw::kOwn);   // vehicle 1's gains differ
  d.gains.ki_z = std::numeric_limits<double>::quiet_NaN();  // a bridge with no integrator
  EXPECT_EQ(law_of(d, controllers[1]), VehicleLaw::kOwn);
}

TEST(Messages, KindsHaveTheNamesOfEventsCsv) {
  EXPECT_STREQ(incident_name(IncidentKind::kRowsLost), "rows lost");
  EXPECT_STREQ(incident_name(static_cast<IncidentKind>(42)), "incident");
  EXPECT_EQ(report_name(ReportKind::kDisturbance), "disturbance");
  EXPECT_EQ(report_name(static_cast<ReportKind>(9)), "kind 9");
}

TEST(Messages, TheWallClockIsTheEpochsInNanoseconds) {
  const std::int64_t now = wall_clock_ns();
  EXPECT_GT(now, 1'700'000'000'000'000'000);  // after November 2023
  EXPECT_LE(now, wall_clock_ns());
}

}  // namespace
}  // namespace barsim::dds
