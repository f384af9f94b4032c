// Speed of the core on the experiment scenario: one plant step (taut, with
// one or both cables slack, and with a snap), one controller step, one closed-loop step (plant + both controllers + the
// timeline), one full stability analysis, the rows of trajectory.csv, and
// the points of a stability map (barsim map).
// Target: at least 500,000 closed-loop steps per second on one core in
// Release, so that the in-process loop (`barsim sim`) never limits a study.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "core/analysis/stability_report.hpp"
#include "core/run/closed_loop.hpp"
#include "core/run/trajectory_csv.hpp"
#include "core/scenario/scenario.hpp"
#include "core/study/stability_map.hpp"

namespace barsim {
namespace {

const Scenario& experiment() {
  static const Scenario s = load_scenario(std::filesystem::path(BARSIM_SOURCE_DIR) / "scenarios" / "experiment.toml");
  return s;
}

/// The experiment with motion-capture noise and latency, thrust limits,
/// motor lag, drag and a gusty light wind.
const Scenario& realistic_experiment() {
  static const Scenario s =
      load_scenario(std::filesystem::path(BARSIM_SOURCE_DIR) / "scenarios" / "experiment-realistic.toml");
  return s;
}

void BM_PlantStep(benchmark::State& state) {
  const Scenario& s = experiment();
  Plant plant(s.model, s.simulation.plant(), initial_state(s).x);
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = equilibrium_input(s.model, i) + Vector3(0.01, 0.02, 0.1);
  for (auto _ : state) benchmark::DoNotOptimize(plant.step(loads));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantStep);

/// The experiment's bar hanging level at its start, each vehicle at `extent`
/// of its cable length above its attachment point (< 1: slack).
MechanicalState hanging(const Model& model, double extent1, double extent2) {
  MechanicalState x = initial_state(experiment()).x;
  const double extent[kVehicles] = {extent1, extent2};
  for (int i = 0; i < kVehicles; ++i) {
    x.p_vehicle(i) = x.p() + model.d(i) * x.n() + extent[i] * model.l(i) * Vector3::UnitZ();
  }
  return x;
}

void BM_PlantStepSlack(benchmark::State& state) {
  // range(0): how many cables are slack (1: vehicle 1's; 2: both, the bar ballistic).
  const Scenario& s = experiment();
  const MechanicalState start = hanging(s.model, 0.5, state.range(0) == 2 ? 0.5 : 1.0);
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = equilibrium_input(s.model, i);
  loads.vehicle_force[0] = s.model.m_vehicle(0) * s.model.g() * Vector3::UnitZ();
  const Plant initial(s.model, s.simulation.plant(), start);
  Plant plant = initial;
  std::int64_t k = 0;
  for (auto _ : state) {
    if (++k % 50 == 0) plant = initial;  // well before any snap
    benchmark::DoNotOptimize(plant.step(loads));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantStepSlack)->Arg(1)->Arg(2);

void BM_PlantStepSnap(benchmark::State& state) {
  // A step in which vehicle 1's slack cable snaps taut (located, impulse,
  // modes), from the same state each time.
  const Scenario& s = experiment();
  MechanicalState start = hanging(s.model, 0.999, 1.0);
  start.v_vehicle(0) = Vector3(0.0, 0.0, 0.2);  // reaches its length 1.45 mm away: within the 10 ms step
  Loads loads;
  for (int i = 0; i < kVehicles; ++i) loads.vehicle_force[i] = equilibrium_input(s.model, i);
  const Plant initial(s.model, s.simulation.plant(), start);
  std::int64_t snaps = 0;
  for (auto _ : state) {
    Plant plant = initial;
    snaps += plant.step(loads).cables.event_count;
  }
  if (snaps < static_cast<std::int64_t>(state.iterations())) state.SkipWithError("the step had no snap");
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantStepSnap);

void BM_ControllerStep(benchmark::State& state) {
  const Scenario& s = experiment();
  VehicleController controller(s.believed, 0, s.control.vehicles[0]);
  controller.set_setpoint(s.setpoints.front().setpoint);
  const MechanicalState x = initial_state(s).x;
  for (auto _ : state) benchmark::DoNotOptimize(controller.update(x, 0.01));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ControllerStep);

void BM_ClosedLoopStep(benchmark::State& state) {
  // The body of ClosedLoopSimulation::run, without recording.
  const Scenario& s = experiment();
  const double h = s.simulation.control_period;
  Plant plant(s.model, s.simulation.plant(), initial_state(s).x);
  std::array<VehicleController, kVehicles> controllers{VehicleController(s.believed, 0, s.control.vehicles[0]),
                                                       VehicleController(s.believed, 1, s.control.vehicles[1])};
  DisturbanceSchedule disturbances;
  for (const DisturbanceEvent& e : s.disturbances) disturbances.add(e);
  for (VehicleController& c : controllers) c.set_setpoint(s.setpoints.front().setpoint);
  for (auto _ : state) {
    const std::int64_t k = plant.step_index();
    const MechanicalState& x = plant.state();
    const VehicleCommand a = controllers[0].update(x, h);
    const VehicleCommand b = controllers[1].update(x, h);
    plant.step(with_thrust(disturbances.over_step(k, h, x.n()), {a.thrust, b.thrust}));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosedLoopStep);

void BM_ClosedLoopRun(benchmark::State& state) {
  // The whole 130 s experiment (13,000 steps) through ClosedLoopSimulation:
  // ideal (0) or realistic (1).
  const Scenario& s = state.range(0) == 0 ? experiment() : realistic_experiment();
  std::int64_t steps = 0;
  for (auto _ : state) {
    ClosedLoopSimulation loop(s);
    loop.run([&](const StepRecord& r) { benchmark::DoNotOptimize(r.x.x(0)); });
    steps += s.simulation.steps();
  }
  state.SetItemsProcessed(steps);
}
BENCHMARK(BM_ClosedLoopRun)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_StabilityAnalysis(benchmark::State& state) {
  const Scenario& s = experiment();
  for (auto _ : state) {
    benchmark::DoNotOptimize(analyze_stability(s.model, s.control.vehicles, s.analysis_lambda).max_real_part);
  }
}
BENCHMARK(BM_StabilityAnalysis)->Unit(benchmark::kMicrosecond);

void BM_TrajectoryCsvRows(benchmark::State& state) {
  // The recorder's per-step work on its output: the experiment's rows
  // written to trajectory.csv (the recorder competes with the lockstep loop
  // for the CPU; docs/performance.md).
  const Scenario& s = experiment();
  std::vector<StepRecord> records;
  ClosedLoopSimulation(s).run([&](const StepRecord& r) { records.push_back(r); });
  const auto path = std::filesystem::temp_directory_path() / "barsim_bench_trajectory.csv";
  std::int64_t rows = 0;
  for (auto _ : state) {
    TrajectoryCsvWriter csv(path);
    for (const StepRecord& r : records) csv.write(r);
    rows += csv.rows();
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(rows);
}
BENCHMARK(BM_TrajectoryCsvRows)->Unit(benchmark::kMillisecond);

/// barsim map's points on the experiment's system: (k_r, kp_x) grids of
/// 24 x 24, evaluated on every core (the map's own loop). Target: at least
/// 3,000 points/s on this 2-core machine (items_per_second).
void BM_StabilityMapPoints(benchmark::State& state) {
  static const ScenarioVariation scenario(std::filesystem::path(BARSIM_SOURCE_DIR) / "scenarios" / "experiment.toml");
  const StabilityMap map(scenario, parse_map_axis("control.k_r=1:8:24"), parse_map_axis("control.kp_x=0.2:3:24"), 1);
  const int jobs = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(map.evaluate_all(jobs));
  state.SetItemsProcessed(state.iterations() * 24 * 24);
}
BENCHMARK(BM_StabilityMapPoints)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace barsim

BENCHMARK_MAIN();
