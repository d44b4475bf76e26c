// The bad-input corpus (tests/data/bad/, written by tools/make_bad_inputs.py, listed in its
// cases.json): every case through isolayer-field, and the cases marked `runner` through
// `isolayer run` too. A refused case must exit with status 2 and one stderr line naming the
// file and the problem, and leave no artefact behind; an accepted one (repaired) must write
// a valid field.h5. A crash is a wrong exit status, so it fails the case.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli.h"
#include "error.h"
#include "h5file.h"
#include "mesh_io.h"
#include "params.h"
#include "shapes.h"

using namespace isolayer;
namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = fs::path(ISOLAYER_SOURCE_DIR) / "tests" / "data" / "bad";

struct Case {
  std::string file, what, message, make;
  int status = 0;
  bool accepted = false, runner = false;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }  // for gtest's messages

std::vector<Case> corpus() {
  const auto j = nlohmann::json::parse(test::read_text(kCorpus / "cases.json"));
  std::vector<Case> cases;
  for (const auto& c : j.at("cases"))
    cases.push_back({c.at("file"), c.at("what"), c.at("message"), c.value("make", ""), c.at("status"), c.at("accepted"),
                     c.at("runner")});
  return cases;
}

// The case's input in a fresh directory of its own (so that nothing can appear next to it
// unseen): a copy of the corpus file, or what `make` says, made now.
fs::path prepare(const Case& c) {
  const fs::path p = test::temp_dir("in") / c.file;
  if (c.make == "directory") {
    fs::create_directory(p);
  } else if (c.make == "unreadable") {
    write_mesh(p, test::box(0, 0, 0, 10, 10, 5));  // a good part, but its mode forbids reading it
    fs::permissions(p, fs::perms::none);
  } else {
    EXPECT_TRUE(c.make.empty()) << "unknown 'make' in cases.json: " << c.make;
    fs::copy_file(kCorpus / c.file, p);
  }
  return p;
}

// Root reads a file whatever its mode, so an unreadable file is tried as user nobody.
std::vector<std::string> wrapper_for(const Case& c) {
  if (c.make != "unreadable" || ::geteuid() != 0) return {};
  return {"setpriv", "--reuid=65534", "--regid=65534", "--clear-groups"};
}

fs::path output_dir() {
  const fs::path d = test::temp_dir("out");
  fs::permissions(d, fs::perms::all);  // writable for nobody too: a refusal must be for the input's sake
  return d;
}

int lines_in(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

std::string test_name(const testing::TestParamInfo<Case>& info) {
  std::string n = info.param.file;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

std::vector<Case> runner_cases() {
  std::vector<Case> cases = corpus();
  std::erase_if(cases, [](const Case& c) { return !c.runner; });
  return cases;
}

class BadInput : public testing::TestWithParam<Case> {};
class BadInputRunner : public testing::TestWithParam<Case> {};

}  // namespace

TEST_P(BadInput, FieldStage) {
  const Case& c = GetParam();
  SCOPED_TRACE(c.file + ": " + c.what);
  const fs::path input = prepare(c);
  const auto beside = test::files_in(input.parent_path());
  const fs::path out = output_dir();
  const test::Run r =
      test::run_program("isolayer-field", {input.string(), "-o", (out / "field.h5").string()}, {}, wrapper_for(c));
  EXPECT_EQ(r.status, c.status) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << "expected \"" << c.message << "\" in:\n" << r.err;
  EXPECT_EQ(test::files_in(input.parent_path()), beside) << "something appeared next to the input";
  if (c.accepted) {
    ASSERT_EQ(test::files_in(out), (std::vector<std::string>{"field.h5", "field.xmf"}));
    const h5::Reader field(out / "field.h5");
    EXPECT_NO_THROW(field.validate("field"));
    return;
  }
  EXPECT_EQ(lines_in(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("isolayer-field: " + input.string() + ": ", 0), 0u) << "must start by naming the file: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(test::files_in(out), std::vector<std::string>{}) << "left behind in the output directory";
}

// Through the runner: the same status and message, and for a refusal no output directory.
TEST_P(BadInputRunner, Run) {
  const Case& c = GetParam();
  SCOPED_TRACE(c.file + ": " + c.what);
  const fs::path input = prepare(c);
  const fs::path out = output_dir() / "run";
  // The plan of a repaired odd mesh is accepted whatever its verification says: this is about input.
  const test::Run r = test::run_program("isolayer", {"run", input.string(), "-o", out.string(), "-q", "--set", "verify.accept=true"},
                                        {"SOURCE_DATE_EPOCH=1700000000"}, wrapper_for(c));
  EXPECT_EQ(r.status, c.status) << r.err;
  if (c.accepted) {
    // Every stage of the default pipeline ran on the repaired part.
    for (const auto& stage : load_pipeline({}, {}).stages)
      EXPECT_TRUE(fs::exists(out / (stage.name + ".h5"))) << stage.name;
    EXPECT_TRUE(fs::exists(out / "report.json"));
    return;
  }
  EXPECT_NE(r.err.find(input.string() + ": "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.message), std::string::npos) << "expected \"" << c.message << "\" in:\n" << r.err;
  EXPECT_FALSE(fs::exists(out)) << "the runner left its output directory behind";
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInput, testing::ValuesIn(corpus()), test_name);
INSTANTIATE_TEST_SUITE_P(Corpus, BadInputRunner, testing::ValuesIn(runner_cases()), test_name);

TEST(BadInputCorpus, CoversTheIssuesCasesAndMatchesItsGenerator) {
  const std::vector<Case> cases = corpus();
  EXPECT_GE(cases.size(), 25u);
  std::vector<std::string> listed = {"cases.json"};
  for (const auto& c : cases) {
    if (c.make.empty()) listed.push_back(c.file);
    EXPECT_EQ(c.status, c.accepted ? kExitOk : kExitBadInput) << c.file;
    EXPECT_TRUE(c.accepted || !c.message.empty()) << c.file << ": a refusal needs its expected message";
  }
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(test::files_in(kCorpus), listed) << "files in tests/data/bad and cases.json disagree";
  // The files are exactly what the generator writes (so the corpus can be re-made, not edited).
  const std::string cmd = "cd '" + std::string(ISOLAYER_SOURCE_DIR) + "' && python3 tools/make_bad_inputs.py --check";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}
