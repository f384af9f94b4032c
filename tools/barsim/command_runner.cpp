#include "tools/barsim/command_runner.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace barsim::cli {
namespace {

using dds::Check;
using dds::Unit;

/// --quiet as most subcommands have it.
dds::CommandLine& quiet_flag(dds::CommandLine& command, bool& quiet) {
  return command.flag("--quiet", quiet, "Print nothing but errors");
}

/// The flags of the subcommands that fly a scenario (sim, run).
dds::CommandLine& run_flags(dds::CommandLine& command, bool& allow_unstable, bool& quiet, bool& no_plots, bool& mcap) {
  command.flag("--allow-unstable", allow_unstable,
               "Run even if the linearised closed loop is not Hurwitz (marked in summary.json)");
  return quiet_flag(command, quiet)
      .flag("--no-plots", no_plots, "Do not draw the figures at the end")
      .flag("--mcap", mcap,
            "Also write OUT/run.mcap at the end, for Foxglove, PlotJuggler and rosbag2 (docs/tools.md), even if the "
            "run failed");
}

/// --view of the subcommands that draw the scene (animate, watch).
Check camera_view() {
  return Check::custom([](const std::string& v) {
    return v == "iso" || v == "top" || v == "side" ? std::string() : "expected iso, top or side";
  });
}

}  // namespace

CommandRunner::CommandRunner()
    : app_("barsim: a bar carried by two different UAVs on cables (Pereira, Roque, Dimarogonas, ICRA 2018)") {
  app_.example("barsim analyze scenarios/experiment.toml",
               "Design the gains of the shipped experiment and check its stability conditions.")
      .example("barsim sim scenarios/experiment.toml --out runs/x",
               "Fly it in one process, without DDS; runs/x gets the trajectory, summary.json and the figures.")
      .example("barsim run scenarios/experiment.toml --out runs/y",
               "Fly it as separate processes over DDS: plant, agents, supervisor and recorder.")
      .example("barsim plot runs/y", "Draw the figures of a run directory again.")
      .example(
          "barsim map scenarios/experiment.toml --x pitch_deg=-80:80:65 --y normal_force_ratio=-1.5:3:61 "
          "--out runs/map",
          "A stability map over the setpoint's pitch and normal force.")
      .example("barsim campaign campaign.toml --out runs/campaign --jobs 2",
               "A Monte Carlo campaign over the keys that campaign.toml varies.")
      .example("barsim export runs/y --mcap", "runs/y/run.mcap, to open in Foxglove, PlotJuggler or ros2 bag.");
  add_analyze();
  add_new();
  add_sim();
  add_run();
  add_security();
  add_map();
  add_campaign();
  add_dds_config();
  add_plot();
  add_export();
  add_animate();
  add_watch();
}

int CommandRunner::main(int argc, char** argv) {
  if (const auto status = app_.parse(argc, argv)) return *status;
  return dds::run_main("barsim", std::function<int()>([&] {
                         for (const Subcommand& s : subcommands_) {
                           if (s.command->chosen()) return s.body();
                         }
                         throw std::logic_error("barsim: no subcommand chosen (parse() requires one)");
                       }));
}

void CommandRunner::add(dds::CommandLine& command, std::function<int()> body) {
  subcommands_.push_back(Subcommand{&command, std::move(body)});
}

void CommandRunner::add_analyze() {
  dds::CommandLine& analyze_cmd = app_.subcommand(
      "analyze", "Designed gains, stability conditions and the projected Jacobian against the theory's blocks");
  analyze_cmd.scenario(analyze_options_.scenario)
      .flag("--json", analyze_options_.json, "Print one JSON object instead of tables (docs/analysis.md)")
      .option("--setpoint", analyze_options_.setpoint,
              "Only this setpoint of the timeline, counted from 1: its row, its verdict and its details",
              Check::range(1, 1 << 20))
      .defaults_to("every setpoint, the details of the first")
      .option("--pitch-deg", analyze_options_.pitch_deg, "That setpoint with this pitch instead, -85 to 85",
              Check::range(-85.0, 85.0))
      .unit(Unit::degrees())
      .defaults_to("the setpoint's own")
      .option("--normal-force", analyze_options_.normal_force, "That setpoint with this normal force instead",
              Check::range(-1e5, 1e5))
      .unit(Unit::newtons())
      .defaults_to("the setpoint's own");
  add(analyze_cmd, [this] { return analyze(analyze_options_); });
}

void CommandRunner::add_new() {
  dds::CommandLine& new_cmd = app_.subcommand(
      "new", "Write a scenario file to start from: a commented template that passes analyze, or a shipped scenario");
  new_cmd.option("file", new_options_.file, "The scenario file to write (TOML); refused if it exists, unless --force")
      .defaults_to("none, with --list only")
      .option("--from", new_options_.from,
              "Copy this shipped scenario instead of the template (the names --list prints, e.g. experiment)")
      .argument("NAME")
      .defaults_to("new, the commented template")
      .flag("--force", new_options_.force, "Replace FILE if it exists")
      .flag("--list", new_options_.list, "Print the shipped scenarios' names and descriptions, and write nothing");
  quiet_flag(new_cmd, new_options_.quiet);
  add(new_cmd, [this] { return new_scenario(new_options_); });
}

void CommandRunner::add_sim() {
  dds::CommandLine& sim_cmd =
      app_.subcommand("sim", "Run the closed loop in one process (no DDS) and write the run directory");
  sim_cmd.scenario(sim_options_.scenario)
      .run_directory(sim_options_.out)
      .duration(sim_options_.duration)
      .seed(sim_options_.seed);
  run_flags(sim_cmd, sim_options_.allow_unstable, sim_options_.quiet, sim_options_.no_plots, sim_options_.mcap);
  add(sim_cmd, [this] { return sim(sim_options_); });
}

void CommandRunner::add_run() {
  dds::CommandLine& run_cmd = app_.subcommand(
      "run", "Run plant, agents, supervisor and recorder as separate processes over DDS and write the run directory");
  run_cmd.node_options(run_options_.node).run_directory(run_options_.out);
  run_flags(run_cmd, run_options_.allow_unstable, run_options_.quiet, run_options_.no_plots, run_options_.mcap)
      .option("--external-agent", run_options_.external_agent,
              "Do not start the agent of this vehicle, 1 or 2: a bridge (docs/bridge.md) takes its place",
              Check::range(1, 2))
      .argument("VEHICLE")
      .defaults_to("none, barsim run starts both agents")
      .option("--dds-for", run_options_.middleware_for,
              "This child on another middleware than --dds: ROLE is plant, agent1, agent2, supervisor or recorder, "
              "IMPL cyclone or fastdds")
      .argument("ROLE=IMPL")
      .flag("--rt", run_options_.rt,
            "Hard real time: the plant and the agents at --rt-priority 80 (unless given), and --poll-idle "
            "(docs/runtime.md)")
      .flag("--poll-idle", run_options_.poll_idle,
            "Keep every CPU busy at the lowest priority while the run lasts, so that no CPU halts and wakes late "
            "(costs all idle CPU time; docs/runtime.md)")
      .flag("--secure", run_options_.secure,
            "DDS Security for every process: the identities of --security, else new ones in the run directory's "
            "security/");
  add(run_cmd, [this] { return run(run_options_); });
}

void CommandRunner::add_security() {
  dds::CommandLine& security_cmd =
      app_.subcommand("security", "DDS Security: identities, governance and permissions (docs/security.md)");
  dds::CommandLine& security_init_cmd = security_cmd.subcommand(
      "init", "Make an identity CA, a permissions CA, and for every role a key, a certificate and its permissions");
  security_init_cmd.option("directory", security_options_.directory, "The directory to write, created if missing")
      .required()
      .option("--days", security_options_.days, "How long the certificates and permissions are valid, 1 to 36500",
              Check::range(1, 36500))
      .unit(Unit::days())
      .option("--domain", security_options_.domain, "The one DDS domain the identities may join, 0 to 230",
              Check::range(0, 230))
      .argument("ID")
      .defaults_to("any of 0 to 230")
      .flag("--force", security_options_.force, "Replace identities already in the directory");
  quiet_flag(security_init_cmd, security_options_.quiet);
  add(security_cmd, [this] { return security_init(security_options_); });
}

void CommandRunner::add_map() {
  dds::CommandLine& map_cmd = app_.subcommand(
      "map", "A stability map: the analysis on a grid of two of the scenario's numbers (map.csv, map.png)");
  map_cmd.scenario(map_options_.scenario)
      .option("--x", map_options_.x,
              "The horizontal axis: the scenario's number KEY (docs/analysis.md lists the keys) at N values from LO "
              "to HI")
      .argument("KEY=LO:HI:N")
      .required()
      .option("--y", map_options_.y, "The vertical axis, as --x")
      .argument("KEY=LO:HI:N")
      .required()
      .option("--out", map_options_.out, "The directory to write map.csv, map.json and map.png to, created if missing")
      .argument("DIR")
      .required()
      .option("--setpoint", map_options_.setpoint, "Analyse the equilibrium of this setpoint, counted from 1",
              Check::range(1, 1 << 20))
      .option("--metric", map_options_.metric,
              "What the colours show: max_real_part, the slowest eigenvalue's real part",
              Check::custom(
                  [](const std::string& m) { return m == "max_real_part" ? std::string() : "expected max_real_part"; }))
      .argument("NAME")
      .option("--mark", map_options_.marks, "Also mark the point X,Y on map.png, labelled LABEL")
      .argument("X,Y[,LABEL]")
      .option("--jobs", map_options_.jobs, "How many threads, 1 to 256", Check::range(0, 256))
      .defaults_to("one per core")
      .flag("--quiet", map_options_.quiet, "No progress bar")
      .flag("--no-plots", map_options_.no_plots, "Write map.csv and map.json only");
  add(map_cmd, [this] { return map(map_options_); });
}

void CommandRunner::add_campaign() {
  dds::CommandLine& campaign_cmd = app_.subcommand(
      "campaign",
      "A Monte Carlo campaign over any scenario keys, every sample replayable (campaign.csv, summary.json; "
      "docs/campaigns.md)");
  CampaignOptions& o = campaign_options_;
  campaign_cmd.option("file", o.file, "The campaign file (TOML, docs/campaigns.md)")
      .defaults_to("none, with a subcommand")
      .option("--out", o.out, "The campaign directory to write, created if missing; required with FILE")
      .argument("DIR")
      .defaults_to("none")
      .option("--jobs", o.jobs, "How many threads, 1 to 256", Check::range(0, 256))
      .defaults_to("one per core")
      .flag("--resume", o.resume, "Keep the finished parts in DIR and compute the rest (DIR must hold this campaign)")
      .option("--dask", o.dask, "Compute on this Dask scheduler instead (through barsim-campaign-dask)")
      .argument("tcp://HOST:PORT")
      .defaults_to("none, on this machine")
      .option("--chunk-size", o.chunk_size, "Samples per part (a task on Dask), 1 to 1000000",
              Check::range(0, 1'000'000))
      .defaults_to("at most 50, about four parts per thread; Dask: barsim-campaign-dask's")
      .flag("--quiet", o.quiet, "No progress line")
      .flag("--no-plots", o.no_plots, "Write campaign.csv and summary.json only");
  add_campaign_directory_commands(campaign_cmd);
  campaign_cmd.subcommands_optional();
  add(campaign_cmd, [this] { return campaign(campaign_options_); });
}

void CommandRunner::add_campaign_directory_commands(dds::CommandLine& campaign_cmd) {
  const auto sample_of = [](dds::CommandLine& command, CampaignSampleOptions& o) -> dds::CommandLine& {
    return command.option("directory", o.directory, "The campaign directory (from barsim campaign FILE --out DIR)")
        .required()
        .option("sample", o.sample, "The sample K, counted from 0", Check::non_negative())
        .required();
  };
  dds::CommandLine& scenario_cmd = campaign_cmd.subcommand("scenario", "Print sample K's scenario file");
  sample_of(scenario_cmd, campaign_scenario_options_);
  add(scenario_cmd, [this] { return campaign_scenario(campaign_scenario_options_); });

  dds::CommandLine& replay_cmd =
      campaign_cmd.subcommand("replay", "Fly sample K as barsim sim does, into the run directory RUN");
  sample_of(replay_cmd, campaign_replay_options_)
      .option("--out", campaign_replay_options_.out, "The run directory to write, created if missing")
      .argument("RUN")
      .required()
      .flag("--quiet", campaign_replay_options_.quiet, "Print nothing but errors")
      .flag("--no-plots", campaign_replay_options_.no_plots, "Do not draw the figures at the end");
  add(replay_cmd, [this] { return campaign_replay(campaign_replay_options_); });

  CampaignRunOptions& r = campaign_run_options_;
  dds::CommandLine& run_cmd = campaign_cmd.subcommand(
      "run", "Compute one part of the campaign into DIR/parts (the task of barsim-campaign-dask and Slurm)");
  run_cmd.option("directory", r.directory, "The campaign directory")
      .required()
      .option("--samples", r.samples, "The samples A to B-1")
      .argument("A:B")
      .defaults_to("none, --chunk")
      .option("--chunk", r.chunk, "The I-th of N equal ranges of the samples, I from 1 (Slurm's array index)")
      .argument("I/N")
      .defaults_to("none, --samples")
      .flag("--stdout", r.to_stdout, "Write the part's text to standard output instead, and nothing into DIR")
      .option("--jobs", r.jobs, "How many threads, 1 to 256", Check::range(1, 256));
  add(run_cmd, [this] { return campaign_run(campaign_run_options_); });

  dds::CommandLine& slurm_cmd =
      campaign_cmd.subcommand("slurm", "Write DIR/slurm.sh, a Slurm job array of barsim campaign run tasks");
  slurm_cmd.option("directory", campaign_slurm_options_.directory, "The campaign directory")
      .required()
      .option("--tasks", campaign_slurm_options_.tasks, "How many array tasks, 1 to 100000", Check::range(0, 100000))
      .defaults_to("one per 100 samples")
      .option("--from", campaign_slurm_options_.from,
              "Prepare DIR from this campaign file first (campaign.toml, scenario.toml, parts/), computing nothing")
      .defaults_to("DIR is prepared already");
  add(slurm_cmd, [this] { return campaign_slurm(campaign_slurm_options_); });

  dds::CommandLine& merge_cmd = campaign_cmd.subcommand(
      "merge", "Check DIR/parts covers every sample once and write campaign.csv, summary.json and the figures");
  merge_cmd.option("directory", campaign_merge_options_.directory, "The campaign directory")
      .required()
      .flag("--quiet", campaign_merge_options_.quiet, "Print nothing but errors")
      .flag("--no-plots", campaign_merge_options_.no_plots, "Write campaign.csv and summary.json only");
  add(merge_cmd, [this] { return campaign_merge(campaign_merge_options_); });
}

void CommandRunner::add_dds_config() {
  dds::CommandLine& hosts_config_cmd = app_.subcommand(
      "dds-config", "The middleware configuration of one host of a run across hosts (docs/deployment.md)");
  hosts_config_cmd.option("--interface", hosts_config_options_.host.interface, "This host's IPv4 address")
      .argument("ADDRESS")
      .required()
      .middleware(hosts_config_options_.middleware, "The middleware whose configuration to make")
      .option("--peer", hosts_config_options_.host.peers, "Another host's IPv4 address")
      .argument("ADDRESS")
      .option("--max-participants", hosts_config_options_.host.max_participant_index,
              "How many participants this host has at most, 1 to 120 (participant indices 0 to N)",
              Check::range(1, 120))
      .option("--out", hosts_config_options_.out, "The file to write")
      .defaults_to("standard output");
  add(hosts_config_cmd, [this] { return hosts_config(hosts_config_options_); });
}

void CommandRunner::add_plot() {
  dds::CommandLine& plot_cmd = app_.subcommand("plot", "Draw the figures of a run directory (PNG files in it)");
  plot_cmd.option("directory", plot_options_.directory, "The run directory (from barsim sim or run)").required();
  quiet_flag(plot_cmd, plot_options_.quiet);
  add(plot_cmd, [this] { return plot(plot_options_); });
}

void CommandRunner::add_export() {
  dds::CommandLine& export_cmd = app_.subcommand(
      "export", "Write a run directory as an MCAP file for Foxglove, PlotJuggler and rosbag2 (docs/tools.md)");
  export_cmd.option("directory", export_options_.directory, "The run directory (from barsim sim or run)")
      .required()
      .flag("--mcap", export_options_.mcap, "Write MCAP (ROS 2 messages in CDR, zstd chunks): the only format")
      .option("--out", export_options_.out, "The file to write")
      .argument("FILE")
      .defaults_to("DIR/run.mcap");
  quiet_flag(export_cmd, export_options_.quiet);
  add(export_cmd, [this] { return export_run(export_options_); });
}

void CommandRunner::add_animate() {
  dds::CommandLine& animate_cmd =
      app_.subcommand("animate", "A 3D video of a run directory: DIR/animation.mp4 (H.264, through ffmpeg)");
  animate_cmd.option("directory", animate_options_.directory, "The run directory (from barsim sim or run)")
      .required()
      .option("--view", animate_options_.view, "The camera", camera_view())
      .argument("iso|top|side")
      .flag("--gif", animate_options_.gif, "Also write DIR/animation.gif (at most 640 px wide and 10 frames/s)")
      .option("--speed", animate_options_.speed, "Seconds of the run per second of video, 0.01 to 100 (1: real time)",
              Check::range(0.01, 100.0))
      .option("--from", animate_options_.from, "The first instant, in the run's time", Check::range(0.0, 1e7))
      .unit(Unit::seconds())
      .defaults_to("the first row")
      .option("--to", animate_options_.to, "The last instant, in the run's time", Check::range(0.0, 1e7))
      .unit(Unit::seconds())
      .defaults_to("the last row")
      .option("--fps", animate_options_.fps, "Video frames per second, 1 to 120", Check::range(1, 120))
      .option("--size", animate_options_.size, "The video's width and height in pixels, both even")
      .argument("WIDTHxHEIGHT")
      .flag("--quiet", animate_options_.quiet, "Print nothing but errors and warnings");
  add(animate_cmd, [this] { return animate(animate_options_); });
}

void CommandRunner::add_watch() {
  dds::CommandLine& watch_cmd = app_.subcommand(
      "watch", "A live window following a run directory while it is written (the 3D scene, the position error)");
  watch_cmd
      .option("directory", watch_options_.directory, "The run directory being written (by barsim run --out DIR, ...)")
      .required()
      .option("--view", watch_options_.view, "The camera", camera_view())
      .argument("iso|top|side")
      .option("--fps", watch_options_.fps, "Redraws per second at most, 1 to 60", Check::range(1, 60))
      .option("--wait", watch_options_.wait, "How long to wait for the run to start", Check::positive())
      .unit(Unit::seconds())
      .option("--stall", watch_options_.stall, "How long without a new row until the run counts as stopped",
              Check::positive())
      .unit(Unit::seconds())
      .flag("--hold", watch_options_.hold, "Keep the window open after the run ended, until it is closed");
  add(watch_cmd, [this] { return watch(watch_options_); });
}

}  // namespace barsim::cli
