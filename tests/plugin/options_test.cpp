// Tests of typed option validation: defaults, coercion, and a message for every broken rule.
#include "server/plugin/sdk/options.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace graspd::plugin {
namespace {

constexpr std::array<OptionSpec, 4> kSpecs = {{
    {"spacing_m", OptionType::kDouble, "m", "finger spacing", 0.025, nullptr, 0.001, 0.2},
    {"samples", OptionType::kInteger, "1", "grid size", 32, nullptr, 4, 256},
    {"symmetric", OptionType::kBool, "", "require symmetry", 1, nullptr, 0, 1},
    {"mode", OptionType::kString, "", "search mode", 0, "fast", 0, 0},
}};

void ExpectInvalid(const std::map<std::string, OptionValue>& given, const std::string& fragment) {
  const auto result = ValidateOptions("graspd.style.x", kSpecs, given);
  ASSERT_EQ(result.status().code(), absl::StatusCode::kInvalidArgument) << fragment;
  EXPECT_NE(result.status().message().find(fragment), std::string::npos)
      << result.status().message();
  EXPECT_NE(result.status().message().find("graspd.style.x"), std::string::npos);
}

// Every declared option is present after validation, defaulted where not given.
TEST(Options, DefaultsFillTheGaps) {
  const auto values = ValidateOptions("p.q", kSpecs, {{"samples", std::int64_t{64}}});
  ASSERT_TRUE(values.ok()) << values.status();
  EXPECT_DOUBLE_EQ(values->Double("spacing_m"), 0.025);
  EXPECT_EQ(values->Integer("samples"), 64);
  EXPECT_TRUE(values->Bool("symmetric"));
  EXPECT_EQ(values->String("mode"), "fast");
}

// An integral double is accepted as an integer, an integer as a double.
TEST(Options, NumbersAreCoerced) {
  const auto values =
      ValidateOptions("p.q", kSpecs, {{"samples", 16.0}, {"spacing_m", std::int64_t{0}}});
  EXPECT_EQ(values.status().code(), absl::StatusCode::kInvalidArgument);  // 0 m is below min
  const auto ok = ValidateOptions("p.q", kSpecs, {{"samples", 16.0}});
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->Integer("samples"), 16);
}

// Each broken rule is named: unknown option, type, range, non-finite, non-integral.
TEST(Options, EveryBrokenRuleIsNamed) {
  ExpectInvalid({{"spacing", 0.1}}, "has no option 'spacing'");
  ExpectInvalid({{"spacing_m", 0.5}}, "must lie in [0.001, 0.2] m");
  ExpectInvalid({{"spacing_m", std::nan("")}}, "must be finite");
  ExpectInvalid({{"spacing_m", std::string("wide")}}, "must be a number");
  ExpectInvalid({{"samples", 16.5}}, "must be an integer");
  ExpectInvalid({{"samples", std::int64_t{1000}}}, "must lie in [4, 256]");
  ExpectInvalid({{"symmetric", 1.0}}, "must be a boolean");
  ExpectInvalid({{"mode", true}}, "must be a string");
}

// Plugin-side declarations are checked too.
TEST(Options, SpecsAreChecked) {
  EXPECT_TRUE(CheckOptionSpecs(kSpecs).ok());
  const std::array<OptionSpec, 2> twice = {kSpecs[0], kSpecs[0]};
  EXPECT_NE(CheckOptionSpecs(twice).message().find("declared twice"), std::string::npos);
  const std::array<OptionSpec, 1> camel = {
      {{"spacingM", OptionType::kDouble, "m", "x", 0.1, nullptr, 0, 1}}};
  EXPECT_NE(CheckOptionSpecs(camel).message().find("snake_case"), std::string::npos);
}

}  // namespace
}  // namespace graspd::plugin
