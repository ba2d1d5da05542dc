// graspd/client/report/report_html.h: one self-contained HTML page: the report data (JSON),
// the bundled script and style sheet, all inline.
//
// Nothing is fetched when the page is viewed: a Content-Security-Policy of default-src 'none'
// (inline script and style only) makes the browser refuse any request the page might make,
// so a report that works once works offline, from a mail attachment or a CI artifact.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace graspd::client::report {

enum class PageMode {
  kReport,  // the campaign report, with a viewer for each trial that has a scene
  kViewer,  // one trial's viewer filling the page (graspctl view)
  kRender,  // the viewer without controls, one frame, for a screenshot (graspctl render)
};

std::string RenderPage(const nlohmann::json& data, PageMode mode, std::string_view title);

// JSON text safe inside <script type="application/json">: '<', '>' and '&' (which can only occur
// inside JSON strings) written as \u escapes, so no "</script>" or "<!--" can end the element.
std::string JsonForScriptElement(const nlohmann::json& data);

// &, <, >, " as entities.
std::string EscapeHtml(std::string_view text);

}  // namespace graspd::client::report
