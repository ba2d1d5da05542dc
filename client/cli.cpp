#include "client/cli.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/sqlite.h"
#include "client/yaml_reader.h"

namespace graspd::client {
namespace {

constexpr const char* kExitCodesHelp =
    "Exit codes:\n"
    "  0    success\n"
    "  1    usage error: bad flags, bad campaign or object file\n"
    "  2    server or RPC error (the gRPC status is printed), or a server not SERVING\n"
    "  3    the campaign finished but some work items failed (listed on stderr)\n"
    "  4    the local graspd could not be found or started\n"
    "  5    the results database is unusable or holds another campaign\n"
    "  130  interrupted (SIGINT/SIGTERM); finished items are kept, re-run to resume\n"
    "\n"
    "Without --server, graspctl starts a local graspd ($GRASPD_BINARY, or next to graspctl)\n"
    "and stops it afterwards.";

void AddObjectFlags(CLI::App* command, ObjectFlags* flags, bool allow_object_id) {
  command->add_option("file", flags->mesh_file, "mesh file (STL, OBJ or PLY)");
  command->add_option("--primitive", flags->primitive,
                      "KIND:key=value,...: sphere:radius_m=R, 'box:size_m=[X,Y,Z]', "
                      "cylinder:radius_m=R,height_m=H, capsule:radius_m=R,length_m=L");
  command->add_option("--surface", flags->surface,
                      "NAME[:param=value,...]: a named parametric surface (e.g. "
                      "table1_cylinder_full, torus:major_radius_m=0.05)");
  command->add_option("--object", flags->object_yaml,
                      "the object as YAML, as in a campaign file, e.g. "
                      "'{expression: {x: \"0.03*cos(2*_pi*t)\", ...}}'");
  if (allow_object_id) {
    command->add_option("--object-id", flags->object_id, "an id from `graspctl upload`");
  }
  command->add_option("--format", flags->format, "mesh format: auto, stl, obj, ply");
  command->add_option("--scale-to-m", flags->scale_to_m,
                      "mesh units to metres (0.001 for millimetres)");
  command->add_option("--mass-kg", flags->mass_kg, "object mass, kg");
  command->add_option("--density-kg-m3", flags->density_kg_m3, "object density, kg/m^3");
  command->add_option("--name", flags->name, "a name for reports");
}

// The token without surrounding blanks or the newline editors add. @throws CommandError.
std::string ReadTokenFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("--token-file '" + path + "': cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  std::string token = text.str();
  token.erase(0, token.find_first_not_of(" \t\r\n"));
  token.erase(token.find_last_not_of(" \t\r\n") + 1);
  if (token.empty()) throw UsageError("--token-file '" + path + "': the file is empty");
  return token;
}

void AddStyleFlag(CLI::App* command, std::vector<std::string>* styles) {
  command->add_option("--style", *styles,
                      "PLUGIN[:max_candidates=N,option=value,...] (repeatable); default: the "
                      "three built-in styles");
}

}  // namespace

int RunGraspctl(int argc, char** argv) {
  CLI::App app{"graspctl: the command-line client of graspd, the Barrett BH8 grasp server",
               "graspctl"};
  app.require_subcommand(1);
  app.fallthrough();  // global flags may come after the subcommand
  app.footer(kExitCodesHelp);

  GlobalOptions global;
  app.add_option("--server", global.servers,
                 "HOST:PORT, a comma list (round_robin over all), or dns:///NAME:PORT; "
                 "repeatable. Default: start a local graspd")
      ->envname("GRASPCTL_SERVER");
  app.add_option("--timeout", global.timeout_s,
                 "deadline per RPC, s (default: 5 health, 60 queries, 600 evaluations)");
  app.add_option("--tls-ca", global.tls.ca_file, "PEM CA certificate(s) to trust: enables TLS");
  app.add_option("--tls-cert", global.tls.cert_file, "PEM client certificate (mutual TLS)");
  app.add_option("--tls-key", global.tls.key_file, "PEM client private key (mutual TLS)");
  app.add_option("--tls-server-name", global.tls.server_name,
                 "name expected in the server certificate (default: the server's host)");
  CLI::Option* token =
      app.add_option("--token", global.token, "bearer token, sent as `authorization: Bearer TOKEN`")
          ->envname("GRASPCTL_TOKEN");
  std::string token_file;
  app.add_option("--token-file", token_file,
                 "read the bearer token from this file (keeps it out of `ps`)")
      ->excludes(token);
  app.add_option("--graspd", global.graspd_binary, "graspd executable for the local server");
  app.add_option("--graspd-arg", global.graspd_args,
                 "extra argument for the local graspd (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--graspd-log", global.graspd_log, "append the local graspd's output here");
  app.add_flag("-q,--quiet", global.quiet, "no progress or notes on stderr");

  HealthFlags health_flags;
  CLI::App* health = app.add_subcommand("health", "grpc.health.v1 status of each server");
  health->add_option("--service", health_flags.service, "service name; default: the server");
  health->add_flag("--json", health_flags.json, "JSON output");

  PluginsFlags plugins_flags;
  CLI::App* plugins = app.add_subcommand("plugins", "the server's plugins and their options");
  plugins->add_flag("--json", plugins_flags.json, "JSON output");
  plugins->add_flag("-v,--verbose", plugins_flags.verbose, "list every option");

  UploadFlags upload_flags;
  CLI::App* upload = app.add_subcommand("upload", "validate and cache an object; prints its id");
  AddObjectFlags(upload, &upload_flags.object, /*allow_object_id=*/false);
  upload->add_flag("--json", upload_flags.json, "JSON output");

  PlanFlags plan_flags;
  CLI::App* plan = app.add_subcommand("plan", "plan grasp candidates (no simulation)");
  AddObjectFlags(plan, &plan_flags.object, /*allow_object_id=*/true);
  AddStyleFlag(plan, &plan_flags.styles);
  plan->add_option("--friction", plan_flags.friction, "mu for the analytic metrics (0: 0.5)");
  plan->add_option("--seed", plan_flags.seed, "seed of every random draw");
  plan->add_option("--hand-preset", plan_flags.hand_preset, "hand preset (default bh8_282)");
  plan->add_flag("--json", plan_flags.json, "JSON output");

  EvaluateFlags evaluate_flags;
  CLI::App* evaluate =
      app.add_subcommand("evaluate", "plan and evaluate grasps; prints the event stream");
  AddObjectFlags(evaluate, &evaluate_flags.object, /*allow_object_id=*/true);
  AddStyleFlag(evaluate, &evaluate_flags.styles);
  evaluate->add_option("--protocol", evaluate_flags.protocol,
                       "lift|shake|gravity6|tug[:param=value,...], e.g. "
                       "lift:lift_height_m=0.1,hold_s=1 (default lift)");
  evaluate->add_option("--thresholds", evaluate_flags.thresholds,
                       "slip_distance_m=..,slip_rotation_rad=..,drop_distance_m=..");
  evaluate->add_option("--time-step-s", evaluate_flags.time_step_s, "physics step, s");
  evaluate->add_option("--friction", evaluate_flags.friction, "hand-object mu (0: 0.8)");
  evaluate->add_option("--mode", evaluate_flags.mode, "physics or kinematic")
      ->check(CLI::IsMember({"physics", "kinematic"}));
  evaluate->add_option("--seed", evaluate_flags.seed, "seed of every random draw");
  evaluate->add_option("--trajectory-hz", evaluate_flags.trajectory_hz,
                       "trajectory sample rate, Hz (0: none)");
  evaluate->add_option("--max-trajectory-samples", evaluate_flags.max_trajectory_samples,
                       "cap on trajectory samples (0: 2000)");
  evaluate->add_option("--pose", evaluate_flags.pose, "object pose in the world: x,y,z[,yaw]")
      ->delimiter(',');
  evaluate->add_option("--hand-preset", evaluate_flags.hand_preset, "hand preset");
  evaluate->add_flag("--json", evaluate_flags.json, "JSON Lines: one event per line");

  KinematicsFlags kinematics_flags;
  CLI::App* kinematics =
      app.add_subcommand("kinematics", "fingertip positions and Jacobians at a joint state");
  kinematics->add_option("--spread", kinematics_flags.spread_rad, "spread angle, rad");
  kinematics->add_option("--proximal", kinematics_flags.proximal_rad, "F1,F2,F3 proximal, rad")
      ->delimiter(',');
  kinematics->add_option("--distal", kinematics_flags.distal_rad, "F1,F2,F3 distal, rad")
      ->delimiter(',');
  kinematics->add_option("--hand-preset", kinematics_flags.hand_preset, "bh8_282 or paper");
  kinematics->add_flag("--json", kinematics_flags.json, "JSON output");

  CampaignFlags campaign_flags;
  CLI::App* campaign = app.add_subcommand(
      "campaign", "run a campaign file; results go to SQLite, resumable after a kill");
  campaign->add_option("file", campaign_flags.file, "campaign YAML file")->required();
  campaign->add_option("--db", campaign_flags.db,
                       "results database (default: FILE's stem + .sqlite, here)");
  campaign->add_option("-j,--jobs", campaign_flags.jobs, "work items in flight (default 4)");
  campaign->add_option("--shard", campaign_flags.shard,
                       "i/N: run shard i (0-based) of N; every machine computes the same split");
  campaign->add_flag("--force", campaign_flags.force,
                     "replace another campaign in --db (keeps results of shared work items)");
  campaign->add_option("--attempts", campaign_flags.max_attempts,
                       "calls per item on UNAVAILABLE/RESOURCE_EXHAUSTED (default 6)");
  campaign->add_option("--progress", campaign_flags.progress, "auto, bar, lines or none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}));
  campaign->add_option("--csv", campaign_flags.csv, "export results as CSV ('-': stdout)");
  campaign->add_option("--json", campaign_flags.json, "export results as JSON ('-': stdout)");
  campaign->add_flag("--trajectories", campaign_flags.with_trajectories,
                     "include trajectories in the JSON export");
  campaign->add_flag("--dry-run", campaign_flags.dry_run,
                     "print the work list (keys) and exit; no server, no database");
  campaign->add_flag("--no-summary", campaign_flags.no_summary, "skip the summary table");
  campaign->add_option("--report", campaign_flags.report,
                       "HTML report file (default: the database's path with .html)");
  campaign->add_flag("--no-report", campaign_flags.no_report, "write no HTML report");

  ExportFlags export_flags;
  CLI::App* export_command = app.add_subcommand("export", "a results database as CSV or JSON");
  export_command->add_option("db", export_flags.db, "results database")->required();
  export_command->add_option("--csv", export_flags.csv, "CSV file ('-': stdout; the default)");
  export_command->add_option("--json", export_flags.json, "JSON file ('-': stdout)");
  export_command->add_flag("--trajectories", export_flags.with_trajectories,
                           "include trajectories in JSON");

  MergeFlags merge_flags;
  CLI::App* merge = app.add_subcommand(
      "merge", "join shard databases of one campaign (--shard runs) into one database");
  merge->add_option("output", merge_flags.output, "merged database (created if missing)")
      ->required();
  merge->add_option("inputs", merge_flags.inputs, "shard databases")->required();

  SummaryFlags summary_flags;
  CLI::App* summary = app.add_subcommand("summary", "the summary table of a results database");
  summary->add_option("db", summary_flags.db, "results database")->required();
  summary->add_flag("--json", summary_flags.json, "JSON output");

  ReportFlags report_flags;
  CLI::App* report = app.add_subcommand(
      "report", "an HTML report of a results database, with a 3D viewer per trial");
  report->add_option("db", report_flags.db, "results database")->required();
  report->add_option("-o,--output", report_flags.output,
                     "HTML file (default: the database's path with .html)");
  report->add_option("--max-scenes", report_flags.max_scenes,
                     "trials whose 3D scene is embedded (default 200; the rest: graspctl view)");

  ViewFlags view_flags;
  CLI::App* view = app.add_subcommand("view", "one trial's 3D viewer as an HTML file");
  view->add_option("db", view_flags.db, "results database")->required();
  view->add_option("trial", view_flags.trial, "trial id (as in the report), a prefix, or #N")
      ->required();
  view->add_option("-o,--output", view_flags.output,
                   "HTML file (default: <db stem>-<trial id>.html beside the database)");

  RenderFlags render_flags;
  CLI::App* render =
      app.add_subcommand("render", "a PNG of one trial's 3D viewer (headless Chromium)");
  render->add_option("db", render_flags.db, "results database")->required();
  render->add_option("trial", render_flags.trial, "trial id (as in the report), a prefix, or #N")
      ->required();
  render->add_option("-o,--output", render_flags.output, "PNG file (default grasp.png)");
  render->add_option("--at", render_flags.at,
                     "close (end of closing; default), end, start or a time in seconds");
  render->add_option("--width", render_flags.width_px, "pixels (default 960)");
  render->add_option("--height", render_flags.height_px, "pixels (default 720)");
  render->add_option("--chromium", render_flags.chromium,
                     "Chromium executable (default: $GRASPD_CHROMIUM or /usr/bin/chromium)");

  ServoFlags servo_flags;
  CLI::App* servo = app.add_subcommand(
      "servo", "visual servo (ServoService): a recorded stereo folder, or --simulated");
  servo->add_option("dir", servo_flags.dir, "recorded stream folder (formats/stereo-stream.md)");
  servo->add_flag("--simulated", servo_flags.simulated, "the server's cameras and Bullet world");
  servo->add_option("--primitive", servo_flags.primitive, "--simulated: the object (KIND:k=v,...)");
  servo->add_option("--mass-kg", servo_flags.mass_kg, "--simulated: the object's mass, kg");
  servo->add_option("--style", servo_flags.styles, "grasp-style plugin (repeatable)")
      ->allow_extra_args(false);  // one plugin per --style: DIR stays positional
  servo->add_option("--controller", servo_flags.controller, "controller plugin");
  servo->add_flag("--truth", servo_flags.truth, "--simulated: truth plus noise, no rendering");
  servo->add_option("--truth-noise-m", servo_flags.truth_noise_m, "position noise, m");
  servo->add_option("--truth-noise-rad", servo_flags.truth_noise_rad, "rotation noise, rad");
  servo->add_option("--max-frames", servo_flags.max_frames, "frame budget (0: 900)");
  servo->add_option("--friction", servo_flags.friction, "object friction (0: 0.8)");
  servo->add_option("--seed", servo_flags.seed, "seed of every random draw");
  servo->add_option("--hand-preset", servo_flags.hand_preset, "bh8_282 or paper");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // CLI11 says "A subcommand is required" for `graspctl bogus`: name the word instead.
    const std::vector<std::string> left = app.remaining();
    if (app.get_subcommands().empty() && !left.empty() && !left.front().starts_with('-')) {
      std::fprintf(stderr, "graspctl: unknown subcommand '%s'; graspctl --help lists them\n",
                   left.front().c_str());
      return kExitUsage;
    }
    return app.exit(error) == 0 ? kExitOk : kExitUsage;
  }

  try {
    if (!token_file.empty()) global.token = ReadTokenFile(token_file);
    if (*health) return RunHealth(global, health_flags);
    if (*plugins) return RunPlugins(global, plugins_flags);
    if (*upload) return RunUpload(global, upload_flags);
    if (*plan) return RunPlan(global, plan_flags);
    if (*evaluate) return RunEvaluate(global, evaluate_flags);
    if (*kinematics) return RunKinematics(global, kinematics_flags);
    if (*servo) return RunServo(global, servo_flags);
    if (*campaign) return RunCampaign(global, campaign_flags);
    if (*export_command) return RunExport(export_flags);
    if (*merge) return RunMerge(merge_flags);
    if (*summary) return RunSummary(summary_flags);
    if (*report) return RunReport(report_flags);
    if (*view) return RunView(view_flags);
    if (*render) return RunRender(render_flags);
    return kExitUsage;
  } catch (const CommandError& error) {
    std::fprintf(stderr, "graspctl: %s\n", error.what());
    return error.exit_code();
  } catch (const YamlError& error) {
    std::fprintf(stderr, "graspctl: %s\n", error.what());
    return kExitUsage;
  } catch (const SqliteError& error) {
    std::fprintf(stderr, "graspctl: %s\n", error.what());
    return kExitDatabase;
  } catch (const std::exception& error) {
    // Input graspctl did not anticipate (a file system error, ...): report it, never abort.
    std::fprintf(stderr, "graspctl: error: %s\n", error.what());
    return kExitUsage;
  }
}

}  // namespace graspd::client
