#pragma once
// Parameters: the pipeline file (TOML, pipelines/default.toml holds the paper's values),
// `--set section.key=value` overrides, and per-stage specifications with types and ranges.
// Every key is checked at start: an unknown key or a value outside its range is an
// InputError naming the key and what is allowed.
//
// The specifications are the one home of each default, with its unit, range and help (as
// PrusaSlicer's PrintConfig definitions): --help prints them, pipelines/default.toml repeats
// them with comments for the reader, and the options structs' in-class values follow them;
// tests/test_defaults.cpp checks both, key by key. A default derived from another key (the
// string "none": e.g. fill.edge_mm is then process.step_over_mm) is said so in the help and
// in the struct, whose in-class value is written as that derivation (process_defaults.h).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace isolayer {

using ParamValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

struct ParamSpec {
  enum class Kind { Number, Integer, Boolean, Choice, NumberList };
  std::string key;  // within its section, e.g. "method"
  Kind kind = Kind::Number;
  ParamValue default_value;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
  std::vector<std::string> choices;  // Choice
  std::size_t list_size = 0;         // NumberList: exact length (0: any)
  bool allow_none = false;           // Number: the string "none" is allowed too (an option left off)
  std::string unit;                  // "mm", "deg", "" ...
  std::string help;

  std::string range_text() const;     // "(0, inf) mm", "one of heat, exact, height"
  std::string interval_text() const;  // "(0, inf)": min and max alone
  // The default as --help shows it: TOML, numbers in their shortest exact form (0.05, not
  // 0.050000000000000003 as the parameter text keeps them).
  std::string default_text() const;
};

// Spec builders, so that a stage's parameter table reads as a table.
ParamSpec number_param(std::string key, double def, double min, double max, std::string unit, std::string help,
                       bool min_exclusive = false);
// A number that may be left "none" (the default): an option that is off unless given.
ParamSpec optional_number_param(std::string key, double min, double max, std::string unit, std::string help,
                                bool min_exclusive = false);
ParamSpec integer_param(std::string key, std::int64_t def, std::int64_t min, std::int64_t max, std::string help);
ParamSpec bool_param(std::string key, bool def, std::string help);
ParamSpec choice_param(std::string key, std::string def, std::vector<std::string> choices, std::string help);
// A list of numbers; `size` 0 for any length; every entry within [min, max] (or (min, max]).
ParamSpec list_param(std::string key, std::vector<double> def, std::size_t size, std::string unit, std::string help,
                     double min = -std::numeric_limits<double>::infinity(),
                     double max = std::numeric_limits<double>::infinity(), bool min_exclusive = false);

struct StageEntry {
  std::string name;                 // "field": runs isolayer-field, writes DIR/field.h5
  std::vector<std::string> inputs;  // "mesh" or the names of earlier stages
};

// A parsed pipeline file with the overrides applied.
struct PipelineConfig {
  std::string source;  // the file name, for messages
  std::vector<StageEntry> stages;
  std::map<std::string, std::map<std::string, ParamValue>> sections;  // section -> key -> raw value
};

// Reads a pipeline file (or the built-in default when `path` is empty) and applies the
// `--set section.key=value` overrides. Throws InputError on bad TOML or a bad override.
PipelineConfig load_pipeline(const std::filesystem::path& path, const std::vector<std::string>& overrides);

// The resolved parameters of one section: every spec'd key with its value.
class Params {
 public:
  Params() = default;
  Params(std::string section, std::map<std::string, ParamValue> values)
      : section_(std::move(section)), values_(std::move(values)) {}

  double number(std::string_view key) const;
  std::optional<double> optional_number(std::string_view key) const;  // nullopt for "none"
  std::int64_t integer(std::string_view key) const;
  bool boolean(std::string_view key) const;
  const std::string& choice(std::string_view key) const;
  const std::vector<double>& list(std::string_view key) const;

  const std::string& section() const { return section_; }
  const std::map<std::string, ParamValue>& values() const { return values_; }
  // "section.key = value" lines, sorted by key: the text the parameter hash is taken of.
  std::string canonical() const;

 private:
  const ParamValue& at(std::string_view key) const;
  std::string section_;
  std::map<std::string, ParamValue> values_;
};

// Resolves a section against its specs: defaults for absent keys, type and range checks,
// unknown keys rejected. Throws InputError naming `config.source` and the key.
Params resolve_params(const PipelineConfig& config, const std::string& section, const std::vector<ParamSpec>& specs);

// The value as TOML would write it ("heat", 0.5, [0, 0, 90], true).
std::string param_text(const ParamValue& v);

}  // namespace isolayer
