// barsim: the umbrella command line (new, analyze, sim, run, plot, animate, watch, map, security, dds-config).
#include <functional>

#include "runtime/command_line.hpp"
#include "tools/barsim/commands.hpp"

int main(int argc, char** argv) {
  using namespace barsim::cli;
  using barsim::dds::Check;
  using barsim::dds::Unit;
  barsim::dds::CommandLine app(
      "barsim: a bar carried by two different UAVs on cables (Pereira, Roque, Dimarogonas, ICRA 2018)");
  app.example("barsim analyze scenarios/experiment.toml",
              "Design the gains of the shipped experiment and check its stability conditions.")
      .example("barsim sim scenarios/experiment.toml --out runs/x",
               "Fly it in one process, without DDS; runs/x gets the trajectory, summary.json and the figures.")
      .example("barsim run scenarios/experiment.toml --out runs/y",
               "Fly it as separate processes over DDS: plant, agents, supervisor and recorder.")
      .example("barsim plot runs/y", "Draw the figures of a run directory again.")
      .example(
          "barsim map scenarios/experiment.toml --x pitch_deg=-80:80:65 --y normal_force_ratio=-1.5:3:61 "
          "--out runs/map",
          "A stability map over the setpoint's pitch and normal force.");

  AnalyzeOptions analyze_options;
  barsim::dds::CommandLine& analyze_cmd = app.subcommand(
      "analyze", "Designed gains, stability conditions and the projected Jacobian against the theory's blocks");
  analyze_cmd.scenario(analyze_options.scenario)
      .flag("--json", analyze_options.json, "Print one JSON object instead of tables (docs/analysis.md)")
      .option("--setpoint", analyze_options.setpoint,
              "Only this setpoint of the timeline, counted from 1: its row, its verdict and its details",
              Check::range(1, 1 << 20))
      .defaults_to("every setpoint, the details of the first")
      .option("--pitch-deg", analyze_options.pitch_deg, "That setpoint with this pitch instead, -85 to 85",
              Check::range(-85.0, 85.0))
      .unit(Unit::degrees())
      .defaults_to("the setpoint's own")
      .option("--normal-force", analyze_options.normal_force, "That setpoint with this normal force instead",
              Check::range(-1e5, 1e5))
      .unit(Unit::newtons())
      .defaults_to("the setpoint's own");

  NewOptions new_options;
  barsim::dds::CommandLine& new_cmd = app.subcommand(
      "new", "Write a scenario file to start from: a commented template that passes analyze, or a shipped scenario");
  new_cmd.option("file", new_options.file, "The scenario file to write (TOML); refused if it exists, unless --force")
      .defaults_to("none, with --list only")
      .option("--from", new_options.from,
              "Copy this shipped scenario instead of the template (the names --list prints, e.g. experiment)")
      .argument("NAME")
      .defaults_to("new, the commented template")
      .flag("--force", new_options.force, "Replace FILE if it exists")
      .flag("--list", new_options.list, "Print the shipped scenarios' names and descriptions, and write nothing")
      .flag("--quiet", new_options.quiet, "Print nothing but errors");

  SimOptions sim_options;
  barsim::dds::CommandLine& sim_cmd =
      app.subcommand("sim", "Run the closed loop in one process (no DDS) and write the run directory");
  sim_cmd.scenario(sim_options.scenario)
      .run_directory(sim_options.out)
      .duration(sim_options.duration)
      .flag("--allow-unstable", sim_options.allow_unstable,
            "Run even if the linearised closed loop is not Hurwitz (marked in summary.json)")
      .flag("--quiet", sim_options.quiet, "Print nothing but errors")
      .flag("--no-plots", sim_options.no_plots, "Do not draw the figures at the end");

  RunOptions run_options;
  barsim::dds::CommandLine& run_cmd = app.subcommand(
      "run", "Run plant, agents, supervisor and recorder as separate processes over DDS and write the run directory");
  run_cmd.node_options(run_options.node)
      .run_directory(run_options.out)
      .flag("--allow-unstable", run_options.allow_unstable,
            "Run even if the linearised closed loop is not Hurwitz (marked in summary.json)")
      .flag("--quiet", run_options.quiet, "Print nothing but errors")
      .flag("--no-plots", run_options.no_plots, "Do not draw the figures at the end")
      .option("--external-agent", run_options.external_agent,
              "Do not start the agent of this vehicle, 1 or 2: a bridge (docs/bridge.md) takes its place",
              Check::range(1, 2))
      .argument("VEHICLE")
      .defaults_to("none, barsim run starts both agents")
      .option("--dds-for", run_options.middleware_for,
              "This child on another middleware than --dds: ROLE is plant, agent1, agent2, supervisor or recorder, "
              "IMPL cyclone or fastdds")
      .argument("ROLE=IMPL")
      .flag("--rt", run_options.rt,
            "Hard real time: the plant and the agents at --rt-priority 80 (unless given), and --poll-idle "
            "(docs/runtime.md)")
      .flag("--poll-idle", run_options.poll_idle,
            "Keep every CPU busy at the lowest priority while the run lasts, so that no CPU halts and wakes late "
            "(costs all idle CPU time; docs/runtime.md)")
      .flag("--secure", run_options.secure,
            "DDS Security for every process: the identities of --security, else new ones in the run directory's "
            "security/");

  SecurityInitOptions security_options;
  barsim::dds::CommandLine& security_cmd =
      app.subcommand("security", "DDS Security: identities, governance and permissions (docs/security.md)");
  barsim::dds::CommandLine& security_init_cmd = security_cmd.subcommand(
      "init", "Make an identity CA, a permissions CA, and for every role a key, a certificate and its permissions");
  security_init_cmd.option("directory", security_options.directory, "The directory to write, created if missing")
      .required()
      .option("--days", security_options.days, "How long the certificates and permissions are valid, 1 to 36500",
              Check::range(1, 36500))
      .unit(Unit::days())
      .option("--domain", security_options.domain, "The one DDS domain the identities may join, 0 to 230",
              Check::range(0, 230))
      .argument("ID")
      .defaults_to("any of 0 to 230")
      .flag("--force", security_options.force, "Replace identities already in the directory")
      .flag("--quiet", security_options.quiet, "Print nothing but errors");

  MapOptions map_options;
  barsim::dds::CommandLine& map_cmd = app.subcommand(
      "map", "A stability map: the analysis on a grid of two of the scenario's numbers (map.csv, map.png)");
  map_cmd.scenario(map_options.scenario)
      .option("--x", map_options.x,
              "The horizontal axis: the scenario's number KEY (docs/analysis.md lists the keys) at N values from LO "
              "to HI")
      .argument("KEY=LO:HI:N")
      .required()
      .option("--y", map_options.y, "The vertical axis, as --x")
      .argument("KEY=LO:HI:N")
      .required()
      .option("--out", map_options.out, "The directory to write map.csv, map.json and map.png to, created if missing")
      .argument("DIR")
      .required()
      .option("--setpoint", map_options.setpoint, "Analyse the equilibrium of this setpoint, counted from 1",
              Check::range(1, 1 << 20))
      .option("--metric", map_options.metric,
              "What the colours show: max_real_part, the slowest eigenvalue's real part",
              Check::custom(
                  [](const std::string& m) { return m == "max_real_part" ? std::string() : "expected max_real_part"; }))
      .argument("NAME")
      .option("--mark", map_options.marks, "Also mark the point X,Y on map.png, labelled LABEL")
      .argument("X,Y[,LABEL]")
      .option("--jobs", map_options.jobs, "How many threads, 1 to 256", Check::range(0, 256))
      .defaults_to("one per core")
      .flag("--quiet", map_options.quiet, "No progress bar")
      .flag("--no-plots", map_options.no_plots, "Write map.csv and map.json only");

  HostsConfigOptions hosts_config_options;
  barsim::dds::CommandLine& hosts_config_cmd = app.subcommand(
      "dds-config", "The middleware configuration of one host of a run across hosts (docs/deployment.md)");
  hosts_config_cmd.option("--interface", hosts_config_options.host.interface, "This host's IPv4 address")
      .argument("ADDRESS")
      .required()
      .middleware(hosts_config_options.middleware, "The middleware whose configuration to make")
      .option("--peer", hosts_config_options.host.peers, "Another host's IPv4 address")
      .argument("ADDRESS")
      .option("--max-participants", hosts_config_options.host.max_participant_index,
              "How many participants this host has at most, 1 to 120 (participant indices 0 to N)",
              Check::range(1, 120))
      .option("--out", hosts_config_options.out, "The file to write")
      .defaults_to("standard output");

  PlotOptions plot_options;
  barsim::dds::CommandLine& plot_cmd = app.subcommand("plot", "Draw the figures of a run directory (PNG files in it)");
  plot_cmd.option("directory", plot_options.directory, "The run directory (from barsim sim or run)")
      .required()
      .flag("--quiet", plot_options.quiet, "Print nothing but errors");

  const Check view = Check::custom([](const std::string& v) {
    return v == "iso" || v == "top" || v == "side" ? std::string() : "expected iso, top or side";
  });
  AnimateOptions animate_options;
  barsim::dds::CommandLine& animate_cmd =
      app.subcommand("animate", "A 3D video of a run directory: DIR/animation.mp4 (H.264, through ffmpeg)");
  animate_cmd.option("directory", animate_options.directory, "The run directory (from barsim sim or run)")
      .required()
      .option("--view", animate_options.view, "The camera", view)
      .argument("iso|top|side")
      .flag("--gif", animate_options.gif, "Also write DIR/animation.gif (at most 640 px wide and 10 frames/s)")
      .option("--speed", animate_options.speed, "Seconds of the run per second of video, 0.01 to 100 (1: real time)",
              Check::range(0.01, 100.0))
      .option("--from", animate_options.from, "The first instant, in the run's time", Check::range(0.0, 1e7))
      .unit(Unit::seconds())
      .defaults_to("the first row")
      .option("--to", animate_options.to, "The last instant, in the run's time", Check::range(0.0, 1e7))
      .unit(Unit::seconds())
      .defaults_to("the last row")
      .option("--fps", animate_options.fps, "Video frames per second, 1 to 120", Check::range(1, 120))
      .option("--size", animate_options.size, "The video's width and height in pixels, both even")
      .argument("WIDTHxHEIGHT")
      .flag("--quiet", animate_options.quiet, "Print nothing but errors and warnings");

  WatchOptions watch_options;
  barsim::dds::CommandLine& watch_cmd = app.subcommand(
      "watch", "A live window following a run directory while it is written (the 3D scene, the position error)");
  watch_cmd
      .option("directory", watch_options.directory, "The run directory being written (by barsim run --out DIR, ...)")
      .required()
      .option("--view", watch_options.view, "The camera", view)
      .argument("iso|top|side")
      .option("--fps", watch_options.fps, "Redraws per second at most, 1 to 60", Check::range(1, 60))
      .option("--wait", watch_options.wait, "How long to wait for the run to start", Check::positive())
      .unit(Unit::seconds())
      .option("--stall", watch_options.stall, "How long without a new row until the run counts as stopped",
              Check::positive())
      .unit(Unit::seconds())
      .flag("--hold", watch_options.hold, "Keep the window open after the run ended, until it is closed");

  if (const auto status = app.parse(argc, argv)) return *status;
  return barsim::dds::run_main("barsim", std::function<int()>([&] {
                                 if (analyze_cmd.chosen()) return analyze(analyze_options);
                                 if (new_cmd.chosen()) return new_scenario(new_options);
                                 if (sim_cmd.chosen()) return sim(sim_options);
                                 if (plot_cmd.chosen()) return plot(plot_options);
                                 if (animate_cmd.chosen()) return animate(animate_options);
                                 if (watch_cmd.chosen()) return watch(watch_options);
                                 if (map_cmd.chosen()) return map(map_options);
                                 if (security_cmd.chosen()) return security_init(security_options);
                                 if (hosts_config_cmd.chosen()) return hosts_config(hosts_config_options);
                                 return run(run_options);
                               }));
}
