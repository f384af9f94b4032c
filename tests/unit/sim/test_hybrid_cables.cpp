// core/sim/plant with hybrid cables: the physical invariants through slack
// intervals and snaps (momentum, energy at a snap, the ballistic bar), the
// location of events, and the integrator's order across them.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/model/constraints.hpp"
#include "core/model/equilibrium.hpp"
#include "core/sim/cable_impact.hpp"
#include "core/sim/plant.hpp"
#include "tests/unit/support/test_models.hpp"

namespace barsim {
namespace {

Vector3 momentum(const Model& m, const MechanicalState& x) {
  return m.m() * x.v() + m.m_vehicle(0) * x.v_vehicle(0) + m.m_vehicle(1) * x.v_vehicle(1);
}

double total_mass(const Model& m) { return m.m() + m.m_vehicle(0) + m.m_vehicle(1); }

/// The experiment's bar hanging at rest, level along x at 0.4 m, cables vertical.
MechanicalState hanging(const Model& model, double extent1 = 1.0, double extent2 = 1.0) {
  MechanicalState x;
  x.p() = Vector3(0.0, 0.0, 0.4);
  x.n() = Vector3(1.0, 0.0, 0.0);
  const double extent[kVehicles] = {extent1, extent2};
  for (int i = 0; i < kVehicles; ++i) {
    x.p_vehicle(i) = x.p() + model.d(i) * x.n() + extent[i] * model.l(i) * kE3;
  }
  return x;
}

/// The vehicles hold u* (the bar's weight shared, eq. 10); the bar takes
/// `push` [N] upwards over the first `push_steps` steps.
Loads hover_loads(const Model& model, double push, int k, int push_steps) {
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = equilibrium_input(model, i);
  if (k < push_steps) loads.bar_force = push * kE3;
  return loads;
}

struct Flight {
  std::vector<CableEvent> events;
  int steps_with_events = 0;
};

/// Steps a plant `steps` times under hover_loads, calling check(plant, loads) after each step.
template <typename Check>
Flight fly(Plant& plant, const Model& model, double push, int push_steps, int steps, Check&& check) {
  Flight flight;
  for (int k = 0; k < steps; ++k) {
    const Loads loads = hover_loads(model, push, k, push_steps);
    const StepDiagnostics& d = plant.step(loads);
    EXPECT_FALSE(d.cables_chatter);
    for (int e = 0; e < d.cables.event_count; ++e) flight.events.push_back(d.cables.events[e]);
    flight.steps_with_events += d.cables.event_count > 0 ? 1 : 0;
    check(plant, loads, d);
  }
  return flight;
}

int count(const std::vector<CableEvent>& events, CableEventKind kind) {
  int n = 0;
  for (const CableEvent& e : events) n += e.kind == kind ? 1 : 0;
  return n;
}

TEST(HybridCables, AThrownBarGoesSlackAndSnapsBackAndMomentumFollowsTheExternalImpulseEveryStep) {
  const Model model = test::experiment_model();
  PlantSettings settings;
  Plant plant(model, settings, hanging(model));
  const double h = settings.step;
  const Vector3 g_W(0.0, 0.0, -model.g());
  double worst = 0.0;
  Vector3 before = momentum(model, plant.state());
  const Flight flight =
      fly(plant, model, 60.0, 5, 300, [&](const Plant& p, const Loads& loads, const StepDiagnostics&) {
        const Vector3 external =
            loads.bar_force + loads.vehicle_force[0] + loads.vehicle_force[1] + total_mass(model) * g_W;
        const Vector3 after = momentum(model, p.state());
        worst = std::max(worst, (after - before - h * external).norm());
        before = after;
      });
  EXPECT_GE(count(flight.events, CableEventKind::kSlack), 2);
  EXPECT_GE(count(flight.events, CableEventKind::kSnap), 2);
  // Cable impulses are internal: the momentum changes by the external impulse
  // alone, to round-off (momenta of ~10 kg m/s).
  EXPECT_LT(worst, 1e-12);
}

TEST(HybridCables, EventsAreInTimeOrderInsideTheirStepAndTheStepEndsOnTheGrid) {
  const Model model = test::experiment_model();
  PlantSettings settings;
  Plant plant(model, settings, hanging(model));
  double last = 0.0;
  fly(plant, model, 60.0, 5, 300, [&](const Plant& p, const Loads&, const StepDiagnostics& d) {
    for (int e = 0; e < d.cables.event_count; ++e) {
      const CableEvent& event = d.cables.events[e];
      EXPECT_GE(event.t, last);
      EXPECT_GT(event.t, p.time() - settings.step - 1e-15);
      EXPECT_LE(event.t, p.time() + 1e-15);
      last = event.t;
    }
    EXPECT_EQ(p.time(), static_cast<double>(p.step_index()) * settings.step);
    EXPECT_EQ(d.cables.taut, p.cables().taut);
  });
}

TEST(HybridCables, ASlackCableHoldsNoTensionAndItsVehicleStaysInsideItsSphere) {
  const Model model = test::experiment_model();
  Plant plant(model, PlantSettings{}, hanging(model));
  int slack_steps = 0;
  fly(plant, model, 60.0, 5, 300, [&](const Plant& p, const Loads&, const StepDiagnostics& d) {
    const std::array<double, kVehicles> T = p.tensions();
    for (int i = 0; i < kVehicles; ++i) {
      const double chord = cable_vector(model, p.state(), i).norm();
      if (d.cables.taut[i]) {
        EXPECT_NEAR(chord, model.l(i), 1e-12);
        EXPECT_GE(T[i], 0.0);
      } else {
        ++slack_steps;
        EXPECT_EQ(T[i], 0.0);
        EXPECT_LE(chord, model.l(i) * (1.0 + 1e-11));
      }
    }
    EXPECT_LT(p.residual(), 1e-11);
  });
  EXPECT_GT(slack_steps, 20);
}

TEST(HybridCables, ASnapLosesEnergyInelasticallyAndNoneElastically) {
  const Model model = test::experiment_model();
  for (const double e : {0.0, 0.5, 1.0}) {
    PlantSettings settings;
    settings.cables.restitution = e;
    Plant plant(model, settings, hanging(model));
    const Flight flight = fly(plant, model, 60.0, 5, 300, [](const Plant&, const Loads&, const StepDiagnostics&) {});
    int snaps = 0, rebounds = 0;
    for (const CableEvent& event : flight.events) {
      if (event.kind != CableEventKind::kSnap) continue;
      ++snaps;
      EXPECT_GT(event.impulse, 0.0);
      EXPECT_GE(event.energy_lost, -1e-12) << "e = " << e << " at t = " << event.t;
      if (e == 0.0 && snaps == 1) {
        EXPECT_GT(event.energy_lost, 1e-3);
      }
      if (event.taut_after) continue;
      // A rebound (a snap faster than min_rebound_speed with e > 0) reverses
      // the separation: the cable goes slack again.
      ++rebounds;
      EXPECT_GT(e, 0.0);
      if (e == 1.0) {
        EXPECT_NEAR(event.energy_lost, 0.0, 1e-9) << "at t = " << event.t;
      }
    }
    EXPECT_GE(snaps, 1) << "e = " << e;
    if (e > 0.0) {
      EXPECT_GE(rebounds, 1) << "e = " << e;
    }
  }
}

TEST(HybridCables, AHardThrowWithRestitutionBouncesAFewTimesAndNeverChatters) {
  // 300 N for 0.05 s with e = 0.5: the rebounds shrink geometrically until
  // min_rebound_speed ends them (fly() fails on a chattering step).
  const Model model = test::experiment_model();
  PlantSettings settings;
  settings.cables.restitution = 0.5;
  Plant plant(model, settings, hanging(model));
  int most_in_a_step = 0;
  const Flight flight = fly(plant, model, 300.0, 5, 300, [&](const Plant&, const Loads&, const StepDiagnostics& d) {
    most_in_a_step = std::max(most_in_a_step, d.cables.event_count);
  });
  int rebounds = 0;
  for (const CableEvent& e : flight.events) rebounds += e.kind == CableEventKind::kSnap && !e.taut_after ? 1 : 0;
  EXPECT_GE(rebounds, 2);
  EXPECT_LT(most_in_a_step, kMaxCableEvents);
}

TEST(HybridCables, ASpinningSystemInFreeFlightNeverChattersNorGainsEnergy) {
  // Gravity cancelled, random spin: the cables carry only the centripetal
  // load and go slack and snap again and again, at times both in turn.
  std::mt19937 rng(161);
  const Model model = test::experiment_model();
  Plant plant(model, PlantSettings{}, test::random_manifold_mechanical(model, rng));
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = model.m_vehicle(i) * model.g() * kE3;
  loads.bar_force = model.m() * model.g() * kE3;
  const double E0 = kinetic_energy(model, plant.state());
  const Vector3 P0 = momentum(model, plant.state());
  int events = 0;
  double worst_residual = 0.0, highest = 0.0;
  for (int k = 0; k < 40'000; ++k) {
    const StepDiagnostics& d = plant.step(loads);
    ASSERT_FALSE(d.cables_chatter) << "at t = " << plant.time();
    events += d.cables.event_count;
    worst_residual = std::max(worst_residual, plant.residual());
    highest = std::max(highest, kinetic_energy(model, plant.state()));
  }
  EXPECT_GT(events, 20);
  EXPECT_LT(worst_residual, 1e-9);
  EXPECT_LT((highest - E0) / E0, 1e-6);  // RK4's drift over the taut stretches, never a snap's gain
  EXPECT_LT((momentum(model, plant.state()) - P0).norm(), 1e-9);
}

TEST(HybridCables, AnInelasticSnapStopsTheSeparationExactly) {
  const Model model = test::experiment_model();
  MechanicalState x = hanging(model, 0.9, 0.9);
  x.v_vehicle(0) = Vector3(0.0, 0.0, 2.0);  // vehicle 1 leaving the bar
  const Vector3 p0 = momentum(model, x);
  const SnapOutcome outcome = resolve_snap(model, x, {false, false}, SnapSettings{});
  EXPECT_EQ(outcome.impulse[0], 0.0);  // a cable that takes no part takes no impulse
  MechanicalState at_length = hanging(model);
  at_length.v_vehicle(0) = Vector3(0.0, 0.0, 2.0);
  const double speed = separation_speed(model, at_length, 0);
  ASSERT_NEAR(speed, 2.0, 1e-12);
  const SnapOutcome snap = resolve_snap(model, at_length, {true, false}, SnapSettings{});
  EXPECT_GT(snap.impulse[0], 0.0);
  EXPECT_NEAR(separation_speed(model, at_length, 0), 0.0, 1e-14);
  EXPECT_NEAR(
      (momentum(model, at_length) - momentum(model, hanging(model)) - model.m_vehicle(0) * Vector3(0.0, 0.0, 2.0))
          .norm(),
      0.0, 1e-13);
  EXPECT_GT(snap.energy_lost, 0.0);
  EXPECT_EQ(momentum(model, x), p0);
}

TEST(HybridCables, BothCablesSnapJointlyWhenTheyReachTheirLengthsTogether) {
  // The symmetric pairing, the bar level and falling with both vehicles held
  // still: both cables reach their lengths in the same instant.
  const Model model = test::symmetric_model();
  MechanicalState x = hanging(model, 0.95, 0.95);
  x.v() = Vector3(0.0, 0.0, -1.0);
  Plant plant(model, PlantSettings{}, x);
  ASSERT_EQ(plant.cables().taut, (CableModes{false, false}));
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = model.m_vehicle(i) * model.g() * kE3;
  std::vector<CableEvent> snaps;
  for (int k = 0; k < 20 && snaps.empty(); ++k) {
    const StepDiagnostics& d = plant.step(loads);
    for (int e = 0; e < d.cables.event_count; ++e) snaps.push_back(d.cables.events[e]);
  }
  ASSERT_EQ(snaps.size(), 2u);
  EXPECT_EQ(snaps[0].t, snaps[1].t);
  EXPECT_NE(snaps[0].cable, snaps[1].cable);
  EXPECT_NEAR(snaps[0].impulse, snaps[1].impulse, 1e-12 * snaps[0].impulse);
  EXPECT_GT(snaps[0].energy_lost, 0.0);
  EXPECT_EQ(snaps[1].energy_lost, 0.0);  // the instant's loss is on its first snap
  EXPECT_EQ(plant.cables().taut, kBothTaut);
  // The bar stopped: its fall went into the vehicles (equal masses, equal shares).
  EXPECT_NEAR(plant.state().w().norm(), 0.0, 1e-9);
}

/// Both cables slack at the start, every force but gravity zeroed.
struct Ballistic {
  Model model = test::experiment_model();
  MechanicalState start;
  Ballistic() {
    start = hanging(model, 0.5, 0.5);
    start.v() = Vector3(0.3, -0.2, 0.1);
    start.w() = Vector3(0.0, 0.0, 0.4);  // spins about the vertical, orthogonal to n
    for (int i = 0; i < kVehicles; ++i) start.v_vehicle(i) = start.v();
  }
};

TEST(HybridCables, AFreeBarFollowsTheParabolaAndSpinsAtAConstantRateWithConstantEnergy) {
  const Ballistic b;
  Plant plant(b.model, PlantSettings{}, b.start);
  ASSERT_EQ(plant.cables().taut, (CableModes{false, false}));
  const double m = b.model.m();
  const auto energy = [&](const MechanicalState& x) {
    return 0.5 * m * x.v().squaredNorm() + 0.5 * b.model.J() * x.w().squaredNorm() + m * b.model.g() * x.p()(2);
  };
  const double E0 = energy(plant.state());
  for (int k = 0; k < 100; ++k) {
    const StepDiagnostics& d = plant.step(Loads{});
    ASSERT_EQ(d.cables.event_count, 0) << "at t = " << plant.time();
    const double t = plant.time();
    const Vector3 parabola = b.start.p() + b.start.v() * t - 0.5 * b.model.g() * t * t * kE3;
    EXPECT_LT((plant.state().p() - parabola).norm(), 1e-12) << "at t = " << t;
    EXPECT_NEAR(plant.state().w().norm(), 0.4, 1e-12);
    const Vector3 n_exact(std::cos(0.4 * t), std::sin(0.4 * t), 0.0);
    EXPECT_LT((plant.state().n() - n_exact).norm(), 1e-10) << "at t = " << t;
    EXPECT_NEAR(energy(plant.state()), E0, 1e-11 * std::abs(E0));
  }
}

/// The time of the first slack event of the thrown bar.
double first_slack(const Model& model, const PlantSettings& settings) {
  Plant plant(model, settings, hanging(model));
  for (int k = 0; k < 100; ++k) {
    const StepDiagnostics& d = plant.step(hover_loads(model, 60.0, k, 5));
    for (int e = 0; e < d.cables.event_count; ++e) {
      if (d.cables.events[e].kind == CableEventKind::kSlack) return d.cables.events[e].t;
    }
  }
  ADD_FAILURE() << "no slack event";
  return 0.0;
}

TEST(HybridCables, TheLocatedSlackTimeConvergesAsTheToleranceShrinks) {
  const Model model = test::experiment_model();
  PlantSettings settings;
  settings.cables.event_tolerance = 1e-15;
  const double reference = first_slack(model, settings);
  for (const double tolerance : {1e-4, 1e-6, 1e-9, 1e-12}) {
    settings.cables.event_tolerance = tolerance;
    EXPECT_LE(std::abs(first_slack(model, settings) - reference), tolerance) << "tolerance " << tolerance;
  }
}

/// The thrown bar's state after 1 s (slack, snaps and all) with `substeps` RK4 steps per period.
MechanicalState thrown_after_a_second(const Model& model, int substeps) {
  PlantSettings settings;
  settings.step = 0.01;
  settings.substeps = substeps;
  Plant plant(model, settings, hanging(model));
  for (int k = 0; k < 100; ++k) plant.step(hover_loads(model, 60.0, k, 5));
  return plant.state();
}

TEST(HybridCables, HalvingTheStepShrinksTheErrorByTheIntegratorsOrderThroughEvents) {
  const Model model = test::experiment_model();
  const MechanicalState reference = thrown_after_a_second(model, 32);
  const double coarse = (thrown_after_a_second(model, 2).x - reference.x).norm();
  const double fine = (thrown_after_a_second(model, 4).x - reference.x).norm();
  // RK4: the error falls by 2^4 per halving; events located to round-off keep it so.
  EXPECT_GT(coarse / fine, 10.0) << "coarse " << coarse << ", fine " << fine;
  EXPECT_GT(coarse, 0.0);
}

TEST(HybridCables, RigidCablesNeverSwitchAndReportTheNegativeTension) {
  const Model model = test::experiment_model();
  PlantSettings settings;
  settings.cables.model = CableModel::kRigid;
  Plant plant(model, settings, hanging(model));
  bool negative = false;
  for (int k = 0; k < 5; ++k) {
    const StepDiagnostics& d = plant.step(hover_loads(model, 60.0, k, 5));
    EXPECT_EQ(d.cables.event_count, 0);
    EXPECT_TRUE(d.slack_is_fault);
    EXPECT_EQ(d.cables.taut, kBothTaut);
    negative = negative || d.min_tension[0] <= 0.0 || d.min_tension[1] <= 0.0;
  }
  EXPECT_TRUE(negative);
}

}  // namespace
}  // namespace barsim
