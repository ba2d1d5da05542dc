// graspd/client/report/report_command.h: graspctl report, view and render (declared with the
// other subcommands in client/commands.h), and the report the campaign command writes.
//
//   graspctl report RESULTS.sqlite [-o report.html] [--max-scenes N]
//       the campaign report: settings, success heat map (object x style), distributions of
//       epsilon, GWS volume and slip, the paper's residuals per style, time per trial, and a
//       3D viewer per trial that has a trajectory. One HTML file, nothing fetched at view time.
//   graspctl view RESULTS.sqlite TRIAL [-o trial.html]
//       one trial's viewer in a page of its own, every trajectory sample kept.
//   graspctl render RESULTS.sqlite TRIAL [-o grasp.png] [--at close|end|start|SECONDS]
//       a PNG of the viewer at one moment, by headless Chromium (headless_chromium.h).
// TRIAL is a trial id ("3f2a9c1b0d4e-0", as the report shows), a unique prefix of one, or #N.
#pragma once

#include <string>

#include "client/report/report_data.h"
#include "client/result_store.h"

namespace graspd::client::report {

// RESULTS.sqlite -> RESULTS.html (any other name: the name + .html).
std::string DefaultReportPath(const std::string& db_path);

// Writes the report of `store` to `path` (replacing it atomically). @throws CommandError.
void WriteReport(ResultStore& store, const std::string& path, const ReportOptions& options);

}  // namespace graspd::client::report
