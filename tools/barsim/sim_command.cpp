// barsim sim: the closed loop in one process, no DDS.
#include <fmt/format.h>
#include <chrono>

#include "core/analysis/stability_report.hpp"
#include "core/run/closed_loop.hpp"
#include "core/run/run_recorder.hpp"
#include "runtime/process/signals.hpp"
#include "tools/barsim/commands.hpp"
#include "tools/barsim/stability_gate.hpp"

namespace barsim::cli {

int sim(const SimOptions& options) {
  const Scenario s = load_scenario(options.scenario, options.duration, options.seed);
  const std::optional<StabilityVerdict> gate = stability_gate(s, options.allow_unstable, "sim");
  if (!gate) return kExitRefusedUnstable;

  RunRecorder recorder(s, options.out);
  ClosedLoopSimulation loop(s);
  const dds::ShutdownSignals signals;  // SIGINT/SIGTERM: stop after the current step, keep what was recorded
  std::int64_t last_step = -1;
  const auto start = std::chrono::steady_clock::now();
  const std::optional<PhysicsFault> fault = loop.run(
      [&](const StepRecord& record) {
        recorder.add(record);
        last_step = record.step;
      },
      [&] { return signals.received() != 0; }, [&](const AppliedEvent& e) { recorder.add_applied(e); });
  const bool interrupted = !fault && last_step < s.simulation.steps();
  if (fault) {
    recorder.add_incident(
        RunIncident{first_step_at(fault->t, s.simulation.control_period), fault->t, "fault", 0, 0.0, fault->message});
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const double steps = static_cast<double>(std::max<std::int64_t>(last_step, 0));
  nlohmann::json extra = {{"mode", "sim"},
                          {"wall_time_s", wall},
                          {"steps_per_second", wall > 0.0 ? steps / wall : 0.0},
                          {"control_period_s", s.simulation.control_period}};
  gate->add_to_summary(extra);
  const RunOutcome outcome = fault         ? RunOutcome::stopped(fault->message)
                             : interrupted ? RunOutcome::interrupted()
                                           : RunOutcome::completed();
  const nlohmann::json summary = recorder.finish(outcome, extra);
  int status = kExitOk;
  if (fault) {
    fmt::print(stderr, "barsim sim: stopped: {}; the run directory holds the steps up to then\n", fault->message);
    status = kExitFailure;
  } else if (interrupted) {
    fmt::print(stderr, "barsim sim: interrupted at step {}; the run directory holds the steps up to then\n", last_step);
    status = kExitInterrupted;
  } else if (!options.quiet) {
    fmt::print("barsim sim: {} steps of {} s ({} s simulated) in {:.3f} s wall; wrote {}\n", s.simulation.steps(),
               s.simulation.control_period, summary["t_final"].get<double>(), wall, options.out.string());
    fmt::print("{}", outcome_text(summary));
  }
  // A run that stopped early is exported too: its file shows how it ended.
  if (options.mcap) status = export_after_run(options.out, "sim", options.quiet, status);
  if (status != kExitOk || options.no_plots) return status;
  return plot_after_run(options.out, "sim", options.quiet);
}

}  // namespace barsim::cli
