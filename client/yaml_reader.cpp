#include "client/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "server/common/strings.h"

namespace graspd::client {
namespace {

YAML::Mark MarkOf(const YAML::Node& node, const YAML::Mark& fallback) {
  if (!node.IsDefined()) return fallback;
  YAML::Mark mark = node.Mark();
  return mark.is_null() ? fallback : mark;
}

// The offset of the first byte that breaks UTF-8 (RFC 3629: no overlong forms, no surrogates,
// nothing above U+10FFFF), or npos when `text` is valid.
std::size_t FirstInvalidUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto lead = static_cast<unsigned char>(text[i]);
    int length = 0;
    unsigned char low = 0x80, high = 0xBF;  // the allowed range of the second byte
    if (lead < 0x80) {
      length = 1;
    } else if (lead >= 0xC2 && lead <= 0xDF) {
      length = 2;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
      length = 3;
      if (lead == 0xE0) low = 0xA0;   // overlong below U+0800
      if (lead == 0xED) high = 0x9F;  // U+D800..U+DFFF are surrogates
    } else if (lead >= 0xF0 && lead <= 0xF4) {
      length = 4;
      if (lead == 0xF0) low = 0x90;   // overlong below U+10000
      if (lead == 0xF4) high = 0x8F;  // above U+10FFFF
    } else {
      return i;
    }
    if (i + static_cast<std::size_t>(length) > text.size()) return i;
    for (int k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]);
      const bool in_range = k == 1 ? (next >= low && next <= high) : (next >= 0x80 && next <= 0xBF);
      if (!in_range) return i;
    }
    i += static_cast<std::size_t>(length);
  }
  return std::string_view::npos;
}

std::string HexByte(unsigned char byte) {
  constexpr char kDigits[] = "0123456789ABCDEF";
  return {'0', 'x', kDigits[byte >> 4], kDigits[byte & 0xF]};
}

// What a node that is not the scalar a reader expected is, for its message.
std::string KindOfValue(const YAML::Node& node) {
  if (!node.IsDefined()) return "";
  if (node.IsSequence()) return ", got a list";
  if (node.IsMap()) return ", got a mapping";
  return "";
}

// What a key that is not text is, for the message.
std::string KindOfKey(const YAML::Node& node) {
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "an empty key";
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

std::vector<std::pair<std::string, YamlValue>> YamlValue::CheckedKeys() const {
  RequireMap();
  std::vector<std::pair<std::string, YamlValue>> keys;
  // yaml-cpp keeps every entry of a repeated key but looks up only the first one, so a
  // repeated key must be refused here or one of its values is silently lost.
  std::map<std::string, YAML::Mark> first_seen;
  for (const auto& entry : *node_) {
    const YAML::Mark mark = MarkOf(entry.first, mark_);
    if (!entry.first.IsScalar()) {
      YamlValue(entry.first, path_, source_, mark)
          .Fail(Cat("keys must be text, found ", KindOfKey(entry.first)));
    }
    const std::string key = entry.first.Scalar();
    YamlValue key_value(entry.first, path_.empty() ? key : Cat(path_, ".", key), source_, mark);
    key_value.RequireUtf8(key);
    auto [first, inserted] = first_seen.emplace(key, mark);
    if (!inserted) {
      key_value.Fail(first->second.is_null() || !source_->with_positions
                         ? std::string("the key is given twice")
                         : Cat("the key is given twice (first at line ", first->second.line + 1,
                               ", column ", first->second.column + 1, ")"));
    }
    keys.emplace_back(key, std::move(key_value));
  }
  return keys;
}

std::vector<std::string> YamlValue::Keys() const {
  std::vector<std::string> keys;
  for (auto& [key, value] : CheckedKeys())
    keys.push_back(key);
  return keys;
}

void YamlValue::RequireKeys(std::initializer_list<std::string_view> allowed) const {
  for (const auto& [key, key_value] : CheckedKeys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string expected;
      for (std::string_view name : allowed)
        expected += (expected.empty() ? "" : ", ") + std::string(name);
      key_value.Fail(Cat("unknown key '", key, "'; expected one of: ", expected));
    }
  }
}

void YamlValue::RequireUtf8(std::string_view text) const {
  const std::size_t bad = FirstInvalidUtf8(text);
  if (bad == std::string_view::npos) return;
  Fail(Cat("the text is not valid UTF-8 (byte ", HexByte(static_cast<unsigned char>(text[bad])),
           " at offset ", bad, "); save the file as UTF-8"));
}

double YamlValue::AsDouble() const {
  if (!is_scalar()) Fail("expected a number" + KindOfValue(*node_));
  const std::string& text = node_->Scalar();
  double value = 0.0;
  const char* end = text.data() + text.size();
  auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || ptr != end) Fail(Cat("expected a number, got '", text, "'"));
  if (!std::isfinite(value)) Fail(Cat("expected a finite number, got '", text, "'"));
  return value;
}

int64_t YamlValue::AsInt() const {
  if (!is_scalar()) Fail("expected an integer" + KindOfValue(*node_));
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
  if (!is_scalar()) Fail("expected text" + KindOfValue(*node_));
  RequireUtf8(node_->Scalar());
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
