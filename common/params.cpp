#include "params.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <toml++/toml.h>

#include "embedded.h"
#include "error.h"

namespace isolayer {
namespace {

std::string number_text(double d) {
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(17);
  s << d;
  return s.str();
}

// The shortest text that reads back as `d` (std::to_chars' round-trip guarantee).
std::string shortest_number_text(double d) {
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, d).ptr;
  return std::string(buffer, end);
}

// Converts a TOML node to a raw value; nullopt for what parameters cannot be.
std::optional<ParamValue> from_toml(const toml::node& n) {
  if (auto v = n.as_floating_point()) return ParamValue(v->get());
  if (auto v = n.as_integer()) return ParamValue(v->get());
  if (auto v = n.as_boolean()) return ParamValue(v->get());
  if (auto v = n.as_string()) return ParamValue(v->get());
  if (auto a = n.as_array()) {
    std::vector<double> list;
    for (const auto& e : *a) {
      if (auto f = e.as_floating_point())
        list.push_back(f->get());
      else if (auto i = e.as_integer())
        list.push_back(static_cast<double>(i->get()));
      else
        return std::nullopt;
    }
    return ParamValue(std::move(list));
  }
  return std::nullopt;
}

// Keys a table may hold; a misspelt one ('input' for 'inputs') would otherwise be ignored.
void check_keys(const toml::table& t, const std::vector<std::string>& known, const std::string& where) {
  for (const auto& [key, _] : t)
    if (std::find(known.begin(), known.end(), key.str()) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(where + ": unknown key '" + std::string(key.str()) + "' (known: " + list + ")");
    }
}

std::vector<StageEntry> parse_stages(const toml::table& root, const std::string& source) {
  std::vector<StageEntry> stages;
  if (const toml::table* p = root["pipeline"].as_table()) check_keys(*p, {"stages"}, source + ": [pipeline]");
  const toml::array* list = root["pipeline"]["stages"].as_array();
  if (!list) throw InputError(source + ": [pipeline] needs a 'stages' list");
  for (const auto& item : *list) {
    const toml::table* t = item.as_table();
    if (!t || !(*t)["name"].is_string())
      throw InputError(source + ": each entry of pipeline.stages needs a 'name' (e.g. { name = \"field\", inputs = [\"mesh\"] })");
    check_keys(*t, {"name", "inputs"}, source + ": pipeline.stages entry '" + (*t)["name"].value_or(std::string()) + "'");
    StageEntry e;
    e.name = (*t)["name"].value_or(std::string());
    if (const toml::node* in = t->get("inputs")) {
      const toml::array* a = in->as_array();
      if (!a || (!a->empty() && !a->is_homogeneous(toml::node_type::string)))
        throw InputError(source + ": pipeline.stages entry '" + e.name + "': 'inputs' must be a list of names");
      for (const auto& i : *a) e.inputs.push_back(i.value_or(std::string()));
    }
    for (const auto& prev : stages)
      if (prev.name == e.name) throw InputError(source + ": stage '" + e.name + "' is listed twice in pipeline.stages");
    for (const auto& i : e.inputs) {
      bool known = i == "mesh";
      for (const auto& prev : stages) known = known || prev.name == i;
      if (!known)
        throw InputError(source + ": stage '" + e.name + "' takes input '" + i +
                         "', which is neither 'mesh' nor an earlier stage");
    }
    stages.push_back(std::move(e));
  }
  return stages;
}

void apply_override(PipelineConfig& c, const std::string& text) {
  const auto eq = text.find('=');
  const auto dot = text.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw InputError("--set " + text + ": expected section.key=value");
  const std::string section = text.substr(0, dot);
  const std::string key = text.substr(dot + 1, eq - dot - 1);
  const std::string value = text.substr(eq + 1);
  if (section.empty() || key.empty()) throw InputError("--set " + text + ": expected section.key=value");
  // The value is read as TOML (numbers, booleans, lists); anything else is a string.
  ParamValue v = value;
  try {
    const toml::table t = toml::parse("v = " + value);
    if (auto parsed = from_toml(*t.get("v"))) v = *parsed;
  } catch (const toml::parse_error&) {
  }
  c.sections[section][key] = v;
}

}  // namespace

std::string ParamSpec::interval_text() const {
  return (min_exclusive ? "(" : "[") + number_text(min) + ", " + number_text(max) + (max_exclusive ? ")" : "]");
}

std::string ParamSpec::range_text() const {
  switch (kind) {
    case Kind::Boolean:
      return "true or false";
    case Kind::Choice: {
      std::string s = "one of ";
      for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
      return s;
    }
    case Kind::NumberList: {
      std::string s = "a list of " + (list_size ? std::to_string(list_size) + " " : std::string()) + "numbers";
      if (std::isfinite(min) || std::isfinite(max)) return s + ", each in " + interval_text() + (unit.empty() ? "" : " " + unit);
      return s + (unit.empty() ? "" : " in " + unit);
    }
    default: {
      std::string s = interval_text();
      if (kind == Kind::Integer) s = "an integer in " + s;
      if (!unit.empty()) s += " " + unit;
      return allow_none ? s + ", or \"none\"" : s;
    }
  }
}

std::string ParamSpec::default_text() const {
  if (const auto* d = std::get_if<double>(&default_value)) return shortest_number_text(*d);
  if (const auto* l = std::get_if<std::vector<double>>(&default_value)) {
    std::string s = "[";
    for (std::size_t i = 0; i < l->size(); ++i) s += (i ? ", " : "") + shortest_number_text((*l)[i]);
    return s + "]";
  }
  return param_text(default_value);
}

ParamSpec number_param(std::string key, double def, double min, double max, std::string unit, std::string help,
                       bool min_exclusive) {
  ParamSpec s;
  s.key = std::move(key);
  s.kind = ParamSpec::Kind::Number;
  s.default_value = def;
  s.min = min;
  s.max = max;
  s.min_exclusive = min_exclusive;
  s.unit = std::move(unit);
  s.help = std::move(help);
  return s;
}
ParamSpec optional_number_param(std::string key, double min, double max, std::string unit, std::string help,
                                bool min_exclusive) {
  ParamSpec s = number_param(std::move(key), 0.0, min, max, std::move(unit), std::move(help), min_exclusive);
  s.default_value = std::string("none");
  s.allow_none = true;
  return s;
}
ParamSpec integer_param(std::string key, std::int64_t def, std::int64_t min, std::int64_t max, std::string help) {
  ParamSpec s;
  s.key = std::move(key);
  s.kind = ParamSpec::Kind::Integer;
  s.default_value = def;
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  s.help = std::move(help);
  return s;
}
ParamSpec bool_param(std::string key, bool def, std::string help) {
  ParamSpec s;
  s.key = std::move(key);
  s.kind = ParamSpec::Kind::Boolean;
  s.default_value = def;
  s.help = std::move(help);
  return s;
}
ParamSpec choice_param(std::string key, std::string def, std::vector<std::string> choices, std::string help) {
  ParamSpec s;
  s.key = std::move(key);
  s.kind = ParamSpec::Kind::Choice;
  s.default_value = std::move(def);
  s.choices = std::move(choices);
  s.help = std::move(help);
  return s;
}
ParamSpec list_param(std::string key, std::vector<double> def, std::size_t size, std::string unit, std::string help,
                     double min, double max, bool min_exclusive) {
  ParamSpec s;
  s.min = min;
  s.max = max;
  s.min_exclusive = min_exclusive;
  s.key = std::move(key);
  s.kind = ParamSpec::Kind::NumberList;
  s.default_value = std::move(def);
  s.list_size = size;
  s.unit = std::move(unit);
  s.help = std::move(help);
  return s;
}

std::string param_text(const ParamValue& v) {
  struct Visitor {
    std::string operator()(double d) const { return number_text(d); }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& l) const {
      std::string s = "[";
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + number_text(l[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

PipelineConfig load_pipeline(const std::filesystem::path& path, const std::vector<std::string>& overrides) {
  PipelineConfig c;
  toml::table root;
  try {
    if (path.empty()) {
      c.source = "pipelines/default.toml (built in)";
      root = toml::parse(embedded::text("default.toml"), std::string_view("default.toml"));
    } else {
      c.source = path.string();
      std::error_code ec;
      if (!std::filesystem::is_regular_file(path, ec)) throw InputError(c.source + ": no such pipeline file");
      root = toml::parse_file(path.string());
    }
  } catch (const toml::parse_error& e) {
    throw InputError(c.source + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  c.stages = parse_stages(root, c.source);
  for (const auto& [section, node] : root) {
    if (section.str() == "pipeline") continue;
    const toml::table* t = node.as_table();
    if (!t) throw InputError(c.source + ": '" + std::string(section.str()) + "' must be a [section]");
    auto& values = c.sections[std::string(section.str())];
    for (const auto& [key, value] : *t) {
      auto v = from_toml(value);
      if (!v)
        throw InputError(c.source + ": " + std::string(section.str()) + "." + std::string(key.str()) +
                         " has a value that is not a number, boolean, string or list of numbers");
      values[std::string(key.str())] = *v;
    }
  }
  for (const auto& o : overrides) apply_override(c, o);
  return c;
}

namespace {
// Checks one raw value against its spec and returns it in the spec's type.
ParamValue check_value(const std::string& where, const ParamSpec& s, const ParamValue& raw) {
  const auto bad = [&](const std::string& what) {
    return InputError(where + ": " + what + " (allowed: " + s.range_text() + ")");
  };
  const auto in_range = [&](double d) {
    if (!std::isfinite(d)) return false;
    if (s.min_exclusive ? !(d > s.min) : !(d >= s.min)) return false;
    if (s.max_exclusive ? !(d < s.max) : !(d <= s.max)) return false;
    return true;
  };
  switch (s.kind) {
    case ParamSpec::Kind::Number: {
      double d;
      if (auto str = std::get_if<std::string>(&raw); str && s.allow_none && *str == "none") return raw;
      if (auto p = std::get_if<double>(&raw))
        d = *p;
      else if (auto i = std::get_if<std::int64_t>(&raw))
        d = static_cast<double>(*i);
      else
        throw bad(param_text(raw) + " is not a number");
      if (!in_range(d)) throw bad(number_text(d) + " is out of range");
      return d;
    }
    case ParamSpec::Kind::Integer: {
      auto i = std::get_if<std::int64_t>(&raw);
      if (!i) throw bad(param_text(raw) + " is not an integer");
      if (!in_range(static_cast<double>(*i))) throw bad(std::to_string(*i) + " is out of range");
      return *i;
    }
    case ParamSpec::Kind::Boolean:
      if (!std::holds_alternative<bool>(raw)) throw bad(param_text(raw) + " is not a boolean");
      return raw;
    case ParamSpec::Kind::Choice: {
      auto str = std::get_if<std::string>(&raw);
      if (!str) throw bad(param_text(raw) + " is not a string");
      for (const auto& c : s.choices)
        if (c == *str) return raw;
      throw bad("\"" + *str + "\" is not a known value");
    }
    case ParamSpec::Kind::NumberList: {
      auto l = std::get_if<std::vector<double>>(&raw);
      if (!l) throw bad(param_text(raw) + " is not a list of numbers");
      if (s.list_size && l->size() != s.list_size) throw bad("the list has " + std::to_string(l->size()) + " entries");
      for (double d : *l) {
        if (!std::isfinite(d)) throw bad("the list holds a non-finite number");
        if (!in_range(d)) throw bad("the list holds " + number_text(d) + ", which is out of range");
      }
      return raw;
    }
  }
  return raw;
}
}  // namespace

Params resolve_params(const PipelineConfig& config, const std::string& section, const std::vector<ParamSpec>& specs) {
  std::map<std::string, ParamValue> values;
  const auto it = config.sections.find(section);
  if (it != config.sections.end()) {
    for (const auto& [key, raw] : it->second) {
      const ParamSpec* spec = nullptr;
      for (const auto& s : specs)
        if (s.key == key) spec = &s;
      if (!spec) {
        std::string known;
        for (const auto& s : specs) known += (known.empty() ? "" : ", ") + s.key;
        throw InputError(config.source + ": unknown parameter '" + section + "." + key + "' (known in [" + section +
                         "]: " + (known.empty() ? "none" : known) + ")");
      }
      values[key] = check_value(config.source + ": " + section + "." + key, *spec, raw);
    }
  }
  for (const auto& s : specs)
    if (!values.count(s.key)) values[s.key] = s.default_value;
  return Params(section, std::move(values));
}

const ParamValue& Params::at(std::string_view key) const {
  const auto it = values_.find(std::string(key));
  if (it == values_.end()) throw std::logic_error("parameter " + section_ + "." + std::string(key) + " has no spec");
  return it->second;
}
double Params::number(std::string_view key) const { return std::get<double>(at(key)); }
std::optional<double> Params::optional_number(std::string_view key) const {
  const ParamValue& v = at(key);
  if (std::holds_alternative<std::string>(v)) return std::nullopt;
  return std::get<double>(v);
}
std::int64_t Params::integer(std::string_view key) const { return std::get<std::int64_t>(at(key)); }
bool Params::boolean(std::string_view key) const { return std::get<bool>(at(key)); }
const std::string& Params::choice(std::string_view key) const { return std::get<std::string>(at(key)); }
const std::vector<double>& Params::list(std::string_view key) const {
  return std::get<std::vector<double>>(at(key));
}

std::string Params::canonical() const {
  std::string s;
  for (const auto& [key, value] : values_) s += section_ + "." + key + " = " + param_text(value) + "\n";
  return s;
}

}  // namespace isolayer
