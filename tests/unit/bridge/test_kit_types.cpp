// The bridge kit's types: the law sees the plant's sample bit for bit, its
// answer's defaults are what docs/bridge.md says, and what it says of its
// gains reaches barsim/vehicle with NaN and +inf where it says nothing.
#include "bridge/kit_types.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/model/equilibrium.hpp"
#include "runtime/process/main_support.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim::bridge {
namespace {

TEST(KitTypes, TheLawSeesThePlantsSampleBitForBit) {
  std::mt19937 rng(3);
  const Model model = test::experiment_model();
  dds::PlantSample sample;
  sample.step = 41;
  sample.t = 0.41;
  sample.x = test::random_manifold_mechanical(model, rng);
  sample.tension = {12.5, 0.1 + 1e-17};
  const State s = state_of(sample);
  EXPECT_EQ(s.step, 41);
  EXPECT_EQ(s.t, 0.41);
  EXPECT_EQ(vector3_of(s.p), sample.x.p());
  EXPECT_EQ(vector3_of(s.n), sample.x.n());
  EXPECT_EQ(vector3_of(s.v), sample.x.v());
  EXPECT_EQ(vector3_of(s.w), sample.x.w());
  for (int i = 0; i < kVehicles; ++i) {
    EXPECT_EQ(vector3_of(s.p_vehicle[static_cast<size_t>(i)]), sample.x.p_vehicle(i));
    EXPECT_EQ(vector3_of(s.v_vehicle[static_cast<size_t>(i)]), sample.x.v_vehicle(i));
  }
  EXPECT_EQ(s.tension, sample.tension);
  EXPECT_FALSE(s.resume_from.has_value());
}

TEST(KitTypes, AnAnswerWithOnlyAThrustGetsTheDocumentedDefaults) {
  Command c;
  c.thrust = {0.0, 3.0, 4.0};
  c.xi = 0.25;
  const VehicleCommand v = command_of(c);
  EXPECT_EQ(v.thrust, Vector3(0.0, 3.0, 4.0));
  EXPECT_EQ(v.u, v.thrust);
  EXPECT_EQ(v.r, Vector3(0.0, 0.6, 0.8));
  EXPECT_EQ(v.r_next, v.r);
  EXPECT_EQ(v.xi_next, 0.25);
  EXPECT_EQ(v.saturated, 0u);
  EXPECT_EQ(command_of(Command{}).r, kE3) << "no thrust: the direction stays up";
  c.next = Onboard{{1.0, 0.0, 0.0}, 2.0};
  c.u = Vector{1.0, 2.0, 3.0};
  EXPECT_EQ(command_of(c).r_next, Vector3::UnitX());
  EXPECT_EQ(command_of(c).xi_next, 2.0);
  EXPECT_EQ(command_of(c).u, Vector3(1.0, 2.0, 3.0));
}

TEST(KitTypes, AVehicleIsDescribedAsTheScenarioSaysWithItsHoverThrust) {
  const Scenario s = load_scenario(BARSIM_SOURCE_DIR "/tests/integration/scenarios/quick.toml");
  const Vehicle v = vehicle_of(s, 1, "my.toml");
  EXPECT_EQ(v.id, 2);
  EXPECT_EQ(v.scenario, "my.toml");
  EXPECT_EQ(v.mass, s.model.m_vehicle(1));
  EXPECT_EQ(v.attachment, s.model.d(1));
  EXPECT_EQ(v.control_period, s.simulation.control_period);
  EXPECT_EQ(vector3_of(v.hover_thrust), equilibrium_input(s.model, 1));
  // Both hover thrusts hold the whole weight (companion eq. 24).
  const double lifted = v.hover_thrust[2] + vehicle_of(s, 0, "my.toml").hover_thrust[2];
  EXPECT_NEAR(lifted, (s.model.m() + s.model.m_vehicle(0) + s.model.m_vehicle(1)) * s.model.g(), 1e-9);
}

TEST(KitTypes, ALawSaysOnlyTheGainsItHas) {
  const ControllerParameters p = described_parameters({{"kp_x", 2.0}, {"saturation.velocity_z", 1.5}});
  EXPECT_EQ(p.gains.kp_x, 2.0);
  EXPECT_TRUE(std::isnan(p.gains.ki_z));
  EXPECT_TRUE(std::isnan(p.bar_mass_estimate));
  EXPECT_EQ(p.saturation.velocity_z, 1.5);
  EXPECT_TRUE(std::isinf(p.saturation.position_x));
  try {
    described_parameters({{"kp_q", 1.0}});
    FAIL() << "an unknown key must throw";
  } catch (const dds::UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key \"kp_q\""), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace barsim::bridge
