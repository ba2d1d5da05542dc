#include "client/report/report_html.h"

#include "client/report/report_assets.h"

namespace graspd::client::report {
namespace {

std::string_view ModeName(PageMode mode) {
  switch (mode) {
    case PageMode::kViewer:
      return "viewer";
    case PageMode::kRender:
      return "render";
    case PageMode::kReport:
      break;
  }
  return "report";
}

}  // namespace

std::string JsonForScriptElement(const nlohmann::json& data) {
  // Invalid UTF-8 in a stored string (a reason, an event) is replaced rather than thrown on.
  const std::string text = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 64);
  for (char c : text) {
    switch (c) {
      case '<':
        out += "\\u003c";
        break;
      case '>':
        out += "\\u003e";
        break;
      case '&':
        out += "\\u0026";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string RenderPage(const nlohmann::json& data, PageMode mode, std::string_view title) {
  const std::string json = JsonForScriptElement(data);
  const std::string_view script = ReportScript();
  const std::string_view styles = ReportStyles();
  std::string page;
  page.reserve(json.size() + script.size() + styles.size() + 1024);
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  page +=
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
      "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data: blob:\">\n";
  page += "<meta name=\"generator\" content=\"graspctl\">\n<title>";
  page += EscapeHtml(title);
  page += "</title>\n<style>\n";
  page += styles;
  page += "\n</style>\n</head>\n<body data-mode=\"";
  page += ModeName(mode);
  page += "\">\n<div id=\"app\"></div>\n";
  page += "<script type=\"application/json\" id=\"graspd-data\">";
  page += json;
  page += "</script>\n<script>\n";
  page += script;
  page += "\n</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace graspd::client::report
