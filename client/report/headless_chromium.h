// graspd/client/report/headless_chromium.h: a screenshot of a local page by headless Chromium.
//
// graspctl render writes a viewer page and has Chromium (Debian's /usr/bin/chromium) save a
// PNG of it: with a fresh profile in a temporary folder, no background networking, component
// updates or first-run work, and software WebGL (SwiftShader), so it runs on a server without
// a GPU or a display. --virtual-time-budget lets the page finish its first frame before the
// picture is taken.
#pragma once

#include <string>

namespace graspd::client::report {

struct ScreenshotRequest {
  std::string chromium;  // empty: $GRASPD_CHROMIUM, else /usr/bin/chromium, else chromium in PATH
  std::string page;      // a local HTML file
  std::string fragment;  // appended to the URL after '#', e.g. "t=1.2"
  std::string png;       // written
  int width_px = 960;
  int height_px = 720;
  double timeout_s = 60.0;
};

// @throws CommandError(kExitUsage) if Chromium is missing, fails, times out or writes no PNG
//         (the end of its output is in the message).
void TakeScreenshot(const ScreenshotRequest& request);

// The Chromium executable that TakeScreenshot would run. @throws CommandError if none.
std::string FindChromium(const std::string& explicit_path);

}  // namespace graspd::client::report
