// graspd/client/report/report_assets.h: the report page's script and style sheet, compiled in.
//
// client/report/web/ is bundled by esbuild at build time (three.js included) into one script
// and one style sheet; web/embed.mjs writes them into a generated source file as string
// literals, so graspctl needs no file and no network to write a self-contained report.
#pragma once

#include <string_view>

namespace graspd::client::report {

std::string_view ReportScript();  // never contains "</script"
std::string_view ReportStyles();  // never contains "</style"

}  // namespace graspd::client::report
