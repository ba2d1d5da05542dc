// Tests of client/report/report_html.h: one page, everything inline, nothing that can escape
// its element.
#include "client/report/report_html.h"

#include <gtest/gtest.h>

#include "client/report/report_assets.h"

namespace graspd::client::report {
namespace {

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++n;
  return n;
}

// Text that would end the script element or open a comment is escaped, and parses back.
TEST(ReportHtml, JsonCannotEndItsScriptElement) {
  const nlohmann::json data = {{"reason", "</script><script>alert(1)</script><!-- & >"}};
  const std::string text = JsonForScriptElement(data);
  EXPECT_EQ(text.find('<'), std::string::npos) << text;
  EXPECT_EQ(text.find('>'), std::string::npos) << text;
  EXPECT_EQ(nlohmann::json::parse(text), data);
}

// The page holds the bundle, the styles and the data inline, forbids every request, and says
// which mode the script should draw.
TEST(ReportHtml, PageIsSelfContained) {
  const std::string page =
      RenderPage({{"campaign", {{"name", "x"}}}}, PageMode::kViewer, "graspd <report>");
  EXPECT_NE(page.find("default-src 'none'"), std::string::npos);
  EXPECT_NE(page.find("<title>graspd &lt;report&gt;</title>"), std::string::npos);
  EXPECT_NE(page.find("data-mode=\"viewer\""), std::string::npos);
  EXPECT_EQ(Count(page, "<script type=\"application/json\" id=\"graspd-data\">"), 1u);
  EXPECT_NE(page.find(std::string(ReportScript())), std::string::npos);
  EXPECT_NE(page.find(std::string(ReportStyles())), std::string::npos);
  // No src= or href= to anything outside: the bundle includes three.js.
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link "), std::string::npos);
}

// The compiled-in bundle is the real one: three.js and the viewer's test hook are in it.
TEST(ReportHtml, BundleHoldsThreeJsAndTheViewer) {
  const std::string_view script = ReportScript();
  EXPECT_GT(script.size(), 100000u);
  EXPECT_NE(script.find("graspdViewer"), std::string_view::npos);
  EXPECT_NE(script.find("webgl2"), std::string_view::npos);
  EXPECT_EQ(script.find("</script"), std::string_view::npos);
  EXPECT_NE(ReportStyles().find(".heatmap"), std::string_view::npos);
}

}  // namespace
}  // namespace graspd::client::report
