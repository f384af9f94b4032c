// barsim sim: the closed loop in one process, no DDS.
#include <chrono>
#include <fmt/format.h>

#include "core/analysis/stability_report.hpp"
#include "core/sim/closed_loop.hpp"
#include "core/sim/run_recorder.hpp"
#include "tools/barsim/commands.hpp"

namespace barsim::cli {

int sim(const SimOptions& options) {
  Scenario s = load_scenario(options.scenario);
  if (options.duration) s.simulation.duration = *options.duration;
  const StabilityReport stability = analyze_stability(s.model, s.control.vehicles, s.analysis_lambda);
  if (!stability.hurwitz && !options.allow_unstable) {
    fmt::print(stderr,
               "barsim sim: refusing to run {}: the linearised closed loop is not Hurwitz (largest real part {}); "
               "see `barsim analyze {}`, or pass --allow-unstable to run it anyway\n",
               s.source, stability.max_real_part, s.source);
    return kExitRefusedUnstable;
  }

  RunRecorder recorder(s, options.out);
  ClosedLoopSimulation loop(s);
  const auto start = std::chrono::steady_clock::now();
  loop.run([&](const StepRecord& record) { recorder.add(record); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const double steps = static_cast<double>(s.simulation.steps());
  const nlohmann::json summary = recorder.finish(
      "completed", {{"mode", "sim"},
                    {"wall_time_s", wall},
                    {"steps_per_second", wall > 0.0 ? steps / wall : 0.0},
                    {"control_period_s", s.simulation.control_period},
                    {"unstable_allowed", options.allow_unstable && !stability.hurwitz},
                    {"analysis", {{"hurwitz", stability.hurwitz}, {"max_real_part", stability.max_real_part}}}});
  if (!options.quiet) {
    fmt::print("barsim sim: {} steps of {} s ({} s simulated) in {:.3f} s wall; wrote {}\n",
               s.simulation.steps(), s.simulation.control_period, summary["t_final"].get<double>(), wall,
               options.out.string());
    fmt::print("  final position error {:.4g} m, yaw error {:.4g} deg; converged: {}\n",
               summary["final"]["position_error_m"].get<double>(), summary["final"]["yaw_error_deg"].get<double>(),
               summary["converged"].get<bool>() ? "yes" : "no");
  }
  return kExitOk;
}

}  // namespace barsim::cli
