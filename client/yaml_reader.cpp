#include "client/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "server/common/strings.h"

namespace graspd::client {
namespace {

YAML::Mark MarkOf(const YAML::Node& node, const YAML::Mark& fallback) {
  if (!node.IsDefined()) return fallback;
  YAML::Mark mark = node.Mark();
  return mark.is_null() ? fallback : mark;
}

std::string Lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace

YamlValue::YamlValue(YAML::Node node, std::string path, std::shared_ptr<const Source> source,
                     YAML::Mark mark)
    : node_(std::make_shared<const YAML::Node>(std::move(node))),
      path_(std::move(path)),
      source_(std::move(source)),
      mark_(mark) {}

YamlValue YamlValue::Root(YAML::Node node, std::string source, bool with_positions) {
  YAML::Mark mark = MarkOf(node, YAML::Mark::null_mark());
  return YamlValue(std::move(node), "",
                   std::make_shared<const Source>(Source{std::move(source), with_positions}), mark);
}

YamlValue YamlValue::Parse(const std::string& text, std::string source) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's lines are 0-based; editors count from 1.
    throw YamlError(Cat(source, ":", e.mark.line + 1, ":", e.mark.column + 1, ": ", e.msg));
  }
  return Root(std::move(node), std::move(source));
}

YamlValue YamlValue::ParseFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw YamlError(Cat(path, ": cannot open the file"));
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path);
}

std::string YamlValue::Where() const {
  std::string where = source_->name;
  if (source_->with_positions && !mark_.is_null())
    where += Cat(":", mark_.line + 1, ":", mark_.column + 1);
  if (!path_.empty()) where += ": " + path_;
  return where;
}

void YamlValue::Fail(const std::string& problem) const {
  throw YamlError(Where() + ": " + problem);
}

YamlValue YamlValue::operator[](std::string_view key) const {
  std::string child_path = path_.empty() ? std::string(key) : Cat(path_, ".", key);
  if (!is_map()) return YamlValue(YAML::Node(), child_path, source_, mark_);
  const YAML::Node& self = *node_;  // const: a lookup must not insert the key
  YAML::Node child = self[std::string(key)];
  return YamlValue(child, child_path, source_, MarkOf(child, mark_));
}

bool YamlValue::has(std::string_view key) const {
  if (!is_map()) return false;
  const YAML::Node& self = *node_;
  return self[std::string(key)].IsDefined();
}

YamlValue YamlValue::At(std::size_t index) const {
  RequireSequence();
  const YAML::Node& self = *node_;
  YAML::Node child = self[index];
  return YamlValue(child, Cat(path_, "[", index, "]"), source_, MarkOf(child, mark_));
}

void YamlValue::RequireMap() const {
  if (!is_map()) Fail("expected a mapping (key: value pairs)");
}

void YamlValue::RequireSequence() const {
  if (!is_sequence()) Fail("expected a list");
}

std::vector<std::string> YamlValue::Keys() const {
  RequireMap();
  std::vector<std::string> keys;
  for (const auto& entry : *node_) {
    if (!entry.first.IsScalar()) {
      YamlValue(entry.first, path_, source_, MarkOf(entry.first, mark_)).Fail("keys must be text");
    }
    keys.push_back(entry.first.Scalar());
  }
  return keys;
}

void YamlValue::RequireKeys(std::initializer_list<std::string_view> allowed) const {
  RequireMap();
  std::set<std::string> seen;
  for (const auto& entry : *node_) {
    const std::string key = entry.first.Scalar();
    YamlValue key_value(entry.first, path_.empty() ? key : Cat(path_, ".", key), source_,
                        MarkOf(entry.first, mark_));
    if (!seen.insert(key).second) key_value.Fail("the key is given twice");
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string expected;
      for (std::string_view name : allowed)
        expected += (expected.empty() ? "" : ", ") + std::string(name);
      key_value.Fail(Cat("unknown key '", key, "'; expected one of: ", expected));
    }
  }
}

double YamlValue::AsDouble() const {
  if (!is_scalar()) Fail("expected a number");
  const std::string& text = node_->Scalar();
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || ptr != end) Fail(Cat("expected a number, got '", text, "'"));
  if (!std::isfinite(value)) Fail(Cat("expected a finite number, got '", text, "'"));
  return value;
}

int64_t YamlValue::AsInt() const {
  if (!is_scalar()) Fail("expected an integer");
  const std::string& text = node_->Scalar();
  int64_t value = 0;
  const char* begin = text.data();
  if (!text.empty() && text[0] == '+') ++begin;  // from_chars does not take a plus sign
  const char* end = text.data() + text.size();
  auto [ptr, error] = std::from_chars(begin, end, value);
  if (error != std::errc() || ptr != end) Fail(Cat("expected an integer, got '", text, "'"));
  return value;
}

bool YamlValue::AsBool() const {
  if (!is_scalar()) Fail("expected true or false");
  const std::string text = Lower(node_->Scalar());
  if (text == "true" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "no" || text == "off") return false;
  Fail(Cat("expected true or false, got '", node_->Scalar(), "'"));
}

std::string YamlValue::AsString() const {
  if (!is_scalar()) Fail("expected text");
  return node_->Scalar();
}

std::vector<double> YamlValue::AsDoubleList() const {
  if (is_scalar()) return {AsDouble()};
  RequireSequence();
  if (node_->size() == 0) Fail("expected at least one number");
  std::vector<double> values;
  for (std::size_t i = 0; i < node_->size(); ++i)
    values.push_back(At(i).AsDouble());
  return values;
}

}  // namespace graspd::client
