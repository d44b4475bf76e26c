// Bad parameters, swept: every parameter of every stage in the default pipeline (as each
// stage's --help lists it, with its range) and of [process] gets values outside what its
// range allows, through --set and through a pipeline file. Each must be refused at start
// (--check-params, which the runner asks of every stage before anything runs) with exit
// status 2 and one line naming the key and the allowed range; its default must pass. Then the
// relations between keys, unknown keys and sections, and the runner leaving nothing behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli.h"
#include "error.h"
#include "params.h"
#include "machine.h"
#include "process_params.h"

using namespace isolayer;
namespace fs = std::filesystem;

namespace {

struct Key {
  std::string stage;    // the executable that checks it
  std::string section;  // [section]
  std::string key;
  std::string default_text;  // as TOML
  std::string range;         // ParamSpec::range_text()
};

std::vector<std::string> stage_names() {
  std::vector<std::string> names;
  for (const auto& s : load_pipeline({}, {}).stages) names.push_back(s.name);
  return names;
}

// "  key = default    help; range" lines of the stage's own "[stage] (...)" block in
// `isolayer-<stage> --help` (the sections it also reads follow, each in its own block).
std::vector<Key> keys_of(const std::string& stage) {
  const test::Run r = test::run_program("isolayer-" + stage, {"--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  std::vector<Key> keys;
  const auto at = r.out.find("\n[" + stage + "] (");
  EXPECT_NE(at, std::string::npos) << stage << " --help lists no parameters:\n" << r.out;
  if (at == std::string::npos) return keys;
  std::size_t pos = r.out.find('\n', at + 1) + 1;
  while (pos < r.out.size()) {
    const std::size_t end = std::min(r.out.find('\n', pos), r.out.size());
    const std::string line = r.out.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty()) break;  // the end of the block
    const auto eq = line.find(" = "), gap = line.find("    ", line.find(" = ") + 3), semi = line.rfind("; ");
    if (line.rfind("  ", 0) != 0 || eq == std::string::npos || gap == std::string::npos || semi == std::string::npos)
      continue;
    keys.push_back({stage, stage, line.substr(2, eq - 2), line.substr(eq + 3, gap - eq - 3), line.substr(semi + 2)});
  }
  return keys;
}

// The keys of one section: a stage's own (from its --help), or [process] and [machine] (shared)
// from their specs, checked through the first stage and through path.
std::vector<Key> keys_in(const std::string& section) {
  std::vector<Key> keys;
  if (section == kProcessSection) {
    for (const auto& spec : process_param_specs())
      keys.push_back({stage_names().front(), kProcessSection, spec.key, param_text(spec.default_value), spec.range_text()});
    return keys;
  }
  if (section == machine::kMachineSection) {
    for (const auto& spec : machine::machine_param_specs())
      keys.push_back({"path", machine::kMachineSection, spec.key, param_text(spec.default_value), spec.range_text()});
    return keys;
  }
  return keys_of(section);
}

std::vector<std::string> sections() {
  std::vector<std::string> s = stage_names();
  s.push_back(kProcessSection);
  s.push_back(machine::kMachineSection);
  return s;
}

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The numbers just outside an interval "[lo, hi]", "(lo, hi)"...: lo itself when lo is left
// out, else lo - 1 (and the same above); none past an infinite end.
std::vector<double> outside(const std::string& interval) {
  std::vector<double> v;
  const auto comma = interval.find(", ");
  const double lo = std::strtod(interval.c_str() + 1, nullptr);
  const double hi = std::strtod(interval.c_str() + comma + 2, nullptr);
  if (std::isfinite(lo)) v.push_back(interval[0] == '(' ? lo : lo - std::max(1.0, std::abs(lo) * 1e-6));
  const char close = interval[interval.find_first_of(")]", comma)];
  if (std::isfinite(hi)) v.push_back(close == ')' ? hi : hi + std::max(1.0, std::abs(hi) * 1e-6));
  return v;
}

std::string interval_in(const std::string& range) {
  const auto open = range.find_first_of("[(");
  const auto close = range.find_first_of(")]", open);
  return open == std::string::npos ? std::string() : range.substr(open, close - open + 1);
}

std::size_t list_size(const std::string& range) {  // "a list of 3 numbers...": 3; 0 for any length
  return static_cast<std::size_t>(std::strtoul(range.c_str() + std::string("a list of ").size(), nullptr, 10));
}

// Values (TOML literals) that `range` does not allow.
std::vector<std::string> bad_values(const Key& k) {
  const std::string& r = k.range;
  if (r == "true or false") return {"\"maybe\"", "1"};
  if (r.rfind("one of ", 0) == 0) return {"\"no_such_choice\"", "2"};
  if (r.rfind("a list of ", 0) == 0) {
    std::vector<std::string> bad = {"\"not a list\"", "[1, \"x\"]", "[nan]"};
    const std::size_t n = list_size(r);
    if (n > 0) {  // one entry too many
      std::string list = "[1";
      for (std::size_t i = 0; i < n; ++i) list += ", 1";
      bad.push_back(list + "]");
    }
    if (r.find(", each in ") != std::string::npos)
      for (double d : outside(interval_in(r))) {
        std::string list = "[" + number(d);
        for (std::size_t i = 1; i < std::max<std::size_t>(n, 1); ++i) list += ", " + number(d);
        bad.push_back(list + "]");
      }
    return bad;
  }
  std::vector<std::string> bad = {"\"abc\"", "nan", "inf"};
  for (double d : outside(interval_in(r))) bad.push_back(number(r.rfind("an integer", 0) == 0 ? std::round(d) : d));
  if (r.rfind("an integer", 0) == 0) bad.push_back("1.5");
  return bad;
}

int lines_in(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

// The refusal contract for one bad value: status 2, one line, the key and its range named.
void expect_refused(const test::Run& r, const Key& k, const std::string& value, const std::string& how) {
  const std::string name = k.section + "." + k.key;
  SCOPED_TRACE(how + " " + name + " = " + value);
  EXPECT_EQ(r.status, kExitBadInput) << r.err;
  EXPECT_EQ(lines_in(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(name), std::string::npos) << "the key is not named: " << r.err;
  EXPECT_NE(r.err.find("(allowed: " + k.range + ")"), std::string::npos) << "the range is not named: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// A pipeline file with the default stage list and one section holding `key = value`.
fs::path pipeline_file(const std::string& section_text) {
  std::string text = "[pipeline]\nstages = [\n";
  for (const auto& s : load_pipeline({}, {}).stages) {
    text += "  { name = \"" + s.name + "\", inputs = [";
    for (std::size_t i = 0; i < s.inputs.size(); ++i) text += (i ? ", \"" : "\"") + s.inputs[i] + "\"";
    text += "] },\n";
  }
  const fs::path p = test::temp_dir("toml") / "pipeline.toml";
  test::write_text(p, text + "]\n" + section_text);
  return p;
}

test::Run check_params(const std::string& stage, std::vector<std::string> args) {
  args.push_back("--check-params");
  return test::run_program("isolayer-" + stage, args);
}

std::string demo_part() { return std::string(ISOLAYER_SOURCE_DIR) + "/data/demo/mushroom.stl"; }

}  // namespace

class EverySection : public testing::TestWithParam<std::string> {};

TEST_P(EverySection, EveryKeyIsRangeCheckedAtStart) {
  const std::vector<Key> keys = keys_in(GetParam());
  EXPECT_FALSE(keys.empty()) << GetParam() << " has no parameters";
  for (const Key& k : keys) {
    const std::string name = k.section + "." + k.key;
    const test::Run ok = check_params(k.stage, {"--set", name + "=" + k.default_text});
    EXPECT_EQ(ok.status, 0) << name << " = " << k.default_text << " (its default) refused: " << ok.err;
    const auto bad = bad_values(k);
    EXPECT_GE(bad.size(), 2u) << name;
    for (const auto& v : bad) expect_refused(check_params(k.stage, {"--set", name + "=" + v}), k, v, "--set");
    // The same through a pipeline file (one bad value suffices: the check is shared).
    const fs::path file = pipeline_file("[" + k.section + "]\n" + k.key + " = " + bad.back() + "\n");
    const test::Run r = check_params(k.stage, {"-c", file.string()});
    expect_refused(r, k, bad.back(), "pipeline file");
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << "the file is not named: " << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(BadParams, EverySection, testing::ValuesIn(sections()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(BadParams, ThePipelineHasManyKeys) {
  std::size_t n = 0;
  for (const auto& s : sections()) n += keys_in(s).size();
  EXPECT_GE(n, 25u);
}

TEST(BadParams, UnknownKeysAreRefusedInEverySection) {
  for (const auto& section : sections()) {
    const std::string stage = section == kProcessSection         ? stage_names().front()
                              : section == machine::kMachineSection ? std::string("path")
                                                                    : section;
    const std::string expected = "unknown parameter '" + section + ".no_such_key'";
    test::Run r = check_params(stage, {"--set", section + ".no_such_key=1"});
    EXPECT_EQ(r.status, kExitBadInput) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("(known in [" + section + "]: "), std::string::npos) << "the known keys are not listed: " << r.err;
    r = check_params(stage, {"-c", pipeline_file("[" + section + "]\nno_such_key = 1\n").string()});
    EXPECT_EQ(r.status, kExitBadInput) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
  }
}

TEST(BadParams, RelationsBetweenProcessKeys) {
  const std::string stage = stage_names().front();
  const auto refused = [&](std::vector<std::string> sets, const std::string& phrase) {
    std::vector<std::string> args;
    for (const auto& s : sets) args.insert(args.end(), {"--set", "process." + s});
    const test::Run r = check_params(stage, args);
    EXPECT_EQ(r.status, kExitBadInput) << r.err;
    EXPECT_EQ(lines_in(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(phrase), std::string::npos) << "expected \"" << phrase << "\" in: " << r.err;
  };
  // τ_l > τ_u.
  refused({"tau_min_mm=0.8", "tau_max_mm=0.6", "tau0_mm=0.7"},
          "process.tau_min_mm (0.80000000000000004) must not exceed process.tau_max_mm (0.59999999999999998)");
  // τ0 outside [τ_l, τ_u].
  refused({"tau0_mm=2"}, "process.tau0_mm (2) must lie in [tau_min_mm, tau_max_mm]");
  refused({"tau0_mm=0.1"}, "process.tau0_mm (0.10000000000000001) must lie in [tau_min_mm, tau_max_mm]");
  // A step-over of zero and a negative thickness: the range.
  refused({"step_over_mm=0"}, "process.step_over_mm: 0 is out of range (allowed: (0, 10] mm)");
  refused({"tau0_mm=-0.5"}, "process.tau0_mm: -0.5 is out of range (allowed: (0, 10] mm)");
  // And a consistent change passes.
  EXPECT_EQ(check_params(stage, {"--set", "process.tau_min_mm=0.2", "--set", "process.tau0_mm=0.25"}).status, 0);
}

TEST(BadParams, PipelineFileStructure) {
  const std::string stage = stage_names().front();
  const auto refused = [&](const std::string& text, const std::string& phrase) {
    const fs::path p = test::temp_dir("toml") / "pipeline.toml";
    test::write_text(p, text);
    const test::Run r = check_params(stage, {"-c", p.string()});
    EXPECT_EQ(r.status, kExitBadInput) << text << "\n" << r.err;
    EXPECT_NE(r.err.find(p.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(phrase), std::string::npos) << "expected \"" << phrase << "\" in: " << r.err;
  };
  refused("[pipeline]\nstages = [ { name = \"field\", inputs = [\"mesh\"] } ]\nstage = 1\n",
          "[pipeline]: unknown key 'stage' (known: stages)");
  refused("[pipeline]\nstages = [ { name = \"field\", input = [\"mesh\"] } ]\n",
          "pipeline.stages entry 'field': unknown key 'input' (known: name, inputs)");
  refused("[pipeline]\nstages = [ { name = \"field\", inputs = \"mesh\" } ]\n", "'inputs' must be a list of names");
  refused("[pipeline]\nstages = [ { name = \"field\", inputs = [\"mesh\"] } ]\n[field]\nmethod = { a = 1 }\n",
          "field.method has a value that is not a number");
  refused("[pipeline]\nstages = [ { name = \"field\", inputs = [\"mesh\"] } ]\n[field\n", "pipeline.toml:3: ");
  refused("", "needs a 'stages' list");
}

// The runner asks every stage first: a bad key of any stage stops it before the first stage
// runs, with the stage's message, and no output directory is made.
TEST(BadParams, TheRunnerRefusesBeforeAnythingRuns) {
  for (const auto& stage : stage_names()) {
    const std::vector<Key> keys = keys_of(stage);
    ASSERT_FALSE(keys.empty()) << stage;
    const Key& k = keys.back();
    const std::string value = bad_values(k).back();
    const fs::path out = test::temp_dir("run") / "out";
    const test::Run r = test::run_program("isolayer", {"run", demo_part(), "-o", out.string(), "--set",
                                                       k.section + "." + k.key + "=" + value});
    EXPECT_EQ(r.status, kExitBadInput) << r.err;
    EXPECT_NE(r.err.find(k.section + "." + k.key), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("running"), std::string::npos) << "a stage ran: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output directory made for " << k.section << "." << k.key;
  }
  const fs::path out = test::temp_dir("run") / "out";
  const test::Run r = test::run_program("isolayer", {"run", demo_part(), "-o", out.string(), "--set", "nosuchstage.x=1"});
  EXPECT_EQ(r.status, kExitBadInput);
  EXPECT_NE(r.err.find("unknown section [nosuchstage]"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}
