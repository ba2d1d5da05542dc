#include "client/report/report_command.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "client/commands.h"
#include "client/exit_codes.h"
#include "client/output_file.h"
#include "client/report/headless_chromium.h"
#include "client/report/report_html.h"
#include "server/common/strings.h"

namespace graspd::client {
namespace {

namespace fs = std::filesystem;
using report::PageMode;

std::string Title(const nlohmann::json& data, std::string_view what) {
  return Cat("graspd ", what, ": ", report::StringField(data["campaign"], "name"));
}

// Written beside the target and renamed over it, so a reader never sees half a page.
void WriteFileAtomically(const std::string& path, const std::string& text) {
  WriteOutputFile(path, [&](std::ostream& out) {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
  });
}

// Read-only: a report never changes the database it reads (result_store.h).
std::unique_ptr<ResultStore> OpenExisting(const std::string& db) {
  return ResultStore::OpenReadOnly(db);
}

// The viewer's start time for --at: the end of closing, the end, the start or seconds.
std::string AtFragment(const std::string& at) {
  if (at == "close" || at == "end" || at == "start") return "at=" + at;
  try {
    std::size_t used = 0;
    const double t_s = std::stod(at, &used);
    if (used == at.size() && t_s >= 0.0) return Cat("at=", t_s);
  } catch (const std::exception&) {
  }
  throw UsageError(Cat("--at '", at, "': expected close, end, start or a time in seconds"));
}

}  // namespace

namespace report {

std::string DefaultReportPath(const std::string& db_path) {
  fs::path path(db_path);
  if (path.extension() == ".sqlite") return path.replace_extension(".html").string();
  return db_path + ".html";
}

void WriteReport(ResultStore& store, const std::string& path, const ReportOptions& options) {
  const nlohmann::json data = BuildReportData(store, options);
  WriteFileAtomically(path, RenderPage(data, PageMode::kReport, Title(data, "report")));
}

}  // namespace report

int RunReport(const ReportFlags& flags) {
  if (flags.max_scenes < 0) throw UsageError("--max-scenes: expected 0 or more");
  std::unique_ptr<ResultStore> store = OpenExisting(flags.db);
  const std::string path =
      flags.output.empty() ? report::DefaultReportPath(flags.db) : flags.output;
  report::ReportOptions options;
  options.max_scenes = static_cast<std::size_t>(flags.max_scenes);
  report::WriteReport(*store, path, options);
  std::printf("%s\n", path.c_str());
  return kExitOk;
}

int RunView(const ViewFlags& flags) {
  std::unique_ptr<ResultStore> store = OpenExisting(flags.db);
  report::ReportOptions options;
  options.only_trial = flags.trial;
  const nlohmann::json data = report::BuildReportData(*store, options);
  const std::string id = report::StringField(data, "only_trial");
  if (data["scenes"].empty()) {
    throw UsageError(Cat("trial ", id,
                         " has no trajectory to show: run the campaign with trajectory: "
                         "{rate_hz: 30}"));
  }
  std::string path = flags.output;
  if (path.empty()) {
    fs::path db(flags.db);
    path = (db.parent_path() / Cat(db.stem().string(), "-", id, ".html")).string();
  }
  WriteFileAtomically(path,
                      report::RenderPage(data, PageMode::kViewer, Title(data, "trial " + id)));
  std::printf("%s\n", path.c_str());
  return kExitOk;
}

int RunRender(const RenderFlags& flags) {
  if (flags.width_px < 64 || flags.width_px > 8192 || flags.height_px < 64 ||
      flags.height_px > 8192) {
    throw UsageError("--width/--height: expected 64 to 8192 pixels");
  }
  const std::string fragment = AtFragment(flags.at);
  std::unique_ptr<ResultStore> store = OpenExisting(flags.db);
  report::ReportOptions options;
  options.only_trial = flags.trial;
  const nlohmann::json data = report::BuildReportData(*store, options);
  const std::string id = report::StringField(data, "only_trial");
  if (data["scenes"].empty()) {
    throw UsageError(Cat("trial ", id,
                         " has no trajectory to draw: run the campaign with trajectory: "
                         "{rate_hz: 30}"));
  }
  const fs::path page =
      fs::temp_directory_path() / Cat("graspctl-render-", getpid(), "-", id, ".html");
  WriteFileAtomically(page.string(),
                      report::RenderPage(data, PageMode::kRender, Title(data, "trial " + id)));
  report::ScreenshotRequest request;
  request.chromium = flags.chromium;
  request.page = page.string();
  request.fragment = fragment;
  request.png = flags.output;
  request.width_px = flags.width_px;
  request.height_px = flags.height_px;
  try {
    report::TakeScreenshot(request);
  } catch (...) {
    std::error_code ignored;
    fs::remove(page, ignored);
    throw;
  }
  std::error_code ignored;
  fs::remove(page, ignored);
  std::printf("%s\n", flags.output.c_str());
  return kExitOk;
}

}  // namespace graspd::client
