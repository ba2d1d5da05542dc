// graspd/client/commands.h: graspctl's subcommands, one function each, with their flags.
//
// Each returns the exit code (exit_codes.h) or throws CommandError; cli.cpp parses the flags
// into these structs. Output: text for people on stdout, or JSON with --json; diagnostics on
// stderr.
#pragma once

#include <string>
#include <vector>

#include "client/cli_shorthand.h"
#include "client/server_session.h"

namespace graspd::client {

struct HealthFlags {
  std::string service;
  bool json = false;
};
int RunHealth(const GlobalOptions& global, const HealthFlags& flags);

struct PluginsFlags {
  bool json = false;
  bool verbose = false;  // list every option
};
int RunPlugins(const GlobalOptions& global, const PluginsFlags& flags);

struct UploadFlags {
  ObjectFlags object;
  bool json = false;
};
int RunUpload(const GlobalOptions& global, const UploadFlags& flags);

struct PlanFlags {
  ObjectFlags object;
  std::vector<std::string> styles;  // empty: the three built-in styles
  double friction = 0.0;
  uint64_t seed = 0;
  std::string hand_preset;
  bool json = false;
};
int RunPlan(const GlobalOptions& global, const PlanFlags& flags);

struct EvaluateFlags {
  ObjectFlags object;
  std::vector<std::string> styles;
  std::string protocol;
  std::string thresholds;
  double time_step_s = 0.0;
  double friction = 0.0;
  std::string mode = "physics";
  uint64_t seed = 0;
  double trajectory_hz = 0.0;
  int max_trajectory_samples = 0;
  std::vector<double> pose;  // x, y, z [, yaw]
  std::string hand_preset;
  bool json = false;  // JSON Lines, one event per line
};
int RunEvaluate(const GlobalOptions& global, const EvaluateFlags& flags);

struct KinematicsFlags {
  double spread_rad = 0.0;
  std::vector<double> proximal_rad;
  std::vector<double> distal_rad;
  std::string hand_preset;
  bool json = false;
};
int RunKinematics(const GlobalOptions& global, const KinematicsFlags& flags);

struct CampaignFlags {
  std::string file;
  std::string db;  // empty: <file stem>.sqlite in the current folder
  int jobs = 4;
  std::string shard = "0/1";
  bool force = false;
  int max_attempts = 6;
  std::string progress = "auto";
  std::string csv;
  std::string json;
  bool with_trajectories = false;
  bool dry_run = false;
  bool no_summary = false;
  std::string report;  // empty: the database's path with .html (report_command.h)
  bool no_report = false;
};
int RunCampaign(const GlobalOptions& global, const CampaignFlags& flags);

struct ExportFlags {
  std::string db;
  std::string csv;
  std::string json;
  bool with_trajectories = false;
};
int RunExport(const ExportFlags& flags);

struct MergeFlags {
  std::string output;               // created if missing
  std::vector<std::string> inputs;  // shard databases of the same campaign
};
int RunMerge(const MergeFlags& flags);

struct SummaryFlags {
  std::string db;
  bool json = false;
};
int RunSummary(const SummaryFlags& flags);

// servo: a recorded stereo folder (formats/stereo-stream.md) or the server's simulated cameras
// through graspd.v1.ServoService; JSON Lines on stdout (commands_servo.cpp).
struct ServoFlags {
  std::string dir;  // positional: the recorded stream
  bool simulated = false;
  std::string primitive = "box:size_m=[0.05,0.07,0.09]";  // --simulated: the object
  double mass_kg = 0.3;
  std::vector<std::string> styles;  // empty: the three built-in styles
  std::string controller;           // empty: graspd.controller.cga_servo
  bool truth = false;               // --simulated: truth plus noise instead of rendering
  double truth_noise_m = 0.001;
  double truth_noise_rad = 0.01;
  int max_frames = 0;
  double friction = 0.0;
  uint64_t seed = 0;
  std::string hand_preset;
};
int RunServo(const GlobalOptions& global, const ServoFlags& flags);

// report, view, render: client/report/ (report_command.h).
struct ReportFlags {
  std::string db;
  std::string output;  // empty: the database's path with .html
  int max_scenes = 200;
};
int RunReport(const ReportFlags& flags);

struct ViewFlags {
  std::string db;
  std::string trial;   // an id, an id prefix or #N
  std::string output;  // empty: <db stem>-<trial id>.html beside the database
};
int RunView(const ViewFlags& flags);

struct RenderFlags {
  std::string db;
  std::string trial;
  std::string output = "grasp.png";
  std::string at = "close";  // close | end | start | a time in seconds
  int width_px = 960;
  int height_px = 720;
  std::string chromium;  // empty: $GRASPD_CHROMIUM or /usr/bin/chromium
};
int RunRender(const RenderFlags& flags);

// The built-in grasp styles graspctl uses when no --style is given.
const std::vector<std::string>& DefaultStyles();

}  // namespace graspd::client
