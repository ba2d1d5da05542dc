// graspd/client/yaml_reader.h: typed, strict reading of YAML with errors that say where.
//
// Campaign files are written by people, so every error names the file, line and column and
// the key path ("objects[2].sphere.radius_m") and says what was expected. Unknown and repeated
// keys are errors too, in every mapping (RequireKeys and Keys both check): a misspelt key
// silently ignored, or one of two values silently dropped, would change a campaign's meaning.
// Text (AsString, keys) must be valid UTF-8, as YAML requires: names end up in JSON and SQLite.
// YamlValue is a cheap value (a shared yaml-cpp node handle plus its path); children are
// read-only. The handle is held by pointer because assigning one YAML::Node to another does
// not rebind it but writes into the document (and throws for absent nodes).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace graspd::client {

// A malformed or invalid YAML document; what() is "source:line:col: path: problem".
class YamlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class YamlValue {
 public:
  // `source` names the document in errors (a file path, or e.g. "--primitive"); nodes built
  // in memory have no positions worth printing (with_positions false).
  static YamlValue Root(YAML::Node node, std::string source, bool with_positions = true);

  // @throws YamlError naming the source and line if `text` is not valid YAML.
  static YamlValue Parse(const std::string& text, std::string source);
  // @throws YamlError if the file cannot be read or is not valid YAML.
  static YamlValue ParseFile(const std::string& path);

  const YAML::Node& node() const { return *node_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_->name; }

  // yaml-cpp throws on type queries of absent nodes, hence the IsDefined() guards.
  bool defined() const { return node_->IsDefined() && !node_->IsNull(); }
  bool is_map() const { return node_->IsDefined() && node_->IsMap(); }
  bool is_sequence() const { return node_->IsDefined() && node_->IsSequence(); }
  bool is_scalar() const { return node_->IsDefined() && node_->IsScalar(); }
  // True for a scalar written in quotes ('2' or "2"): YAML says that is a string.
  bool is_quoted() const { return is_scalar() && node_->Tag() == "!"; }

  // A child of a map; undefined (defined() false) when absent. Positions of absent children
  // are reported at the parent.
  YamlValue operator[](std::string_view key) const;
  // True if this is a map with `key`, even when its value is empty (`lift:`).
  bool has(std::string_view key) const;
  // An element of a sequence.
  YamlValue At(std::size_t index) const;
  std::size_t size() const { return defined() ? node_->size() : 0; }

  // Keys of a map in document order. @throws YamlError if this is not a map, or naming a key
  //         given twice, a key that is not text (a list or a mapping) or not valid UTF-8.
  std::vector<std::string> Keys() const;
  // Keys() plus: @throws YamlError naming the first key not in `allowed` (listing them).
  void RequireKeys(std::initializer_list<std::string_view> allowed) const;

  // Scalars. Each @throws YamlError naming the path and the text found.
  double AsDouble() const;  // finite
  int64_t AsInt() const;
  bool AsBool() const;           // true/false (any case), yes/no, on/off
  std::string AsString() const;  // valid UTF-8
  // A number or a list of numbers, as a list. @throws YamlError if empty.
  std::vector<double> AsDoubleList() const;

  void RequireMap() const;
  void RequireSequence() const;

  // @throws YamlError "source:line:col: path: problem".
  [[noreturn]] void Fail(const std::string& problem) const;
  // "source:line:col: path", the prefix of Fail's messages: for checks made after reading (a
  // plugin option the server does not know) that must still point into the file.
  std::string Where() const;

 private:
  struct Source {
    std::string name;
    bool with_positions = true;
  };
  YamlValue(YAML::Node node, std::string path, std::shared_ptr<const Source> source,
            YAML::Mark mark);
  // The keys of a map, each as a value positioned at the key. @throws YamlError as Keys().
  std::vector<std::pair<std::string, YamlValue>> CheckedKeys() const;
  // @throws YamlError naming this value's path if `text` is not valid UTF-8.
  void RequireUtf8(std::string_view text) const;

  std::shared_ptr<const YAML::Node> node_;
  std::string path_;
  std::shared_ptr<const Source> source_;
  YAML::Mark mark_;
};

}  // namespace graspd::client
