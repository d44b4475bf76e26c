// The stages that read an artefact link none of the algorithms that made it (docs/DESIGN.md,
// "Where code lives"; issue 20): the artefact I/O libraries link only common/, so the symbols
// of CGAL (field's remeshing and exact geodesics, fill's Delaunay refinement), OpenVDB (slice's
// volume field and grid) and the earlier stages' algorithms must not reach the executables of
// the stages that only read those stages' files. Read from the built executables' symbol
// tables (nm), which is what a link line pulls in, whatever the CMake files say.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

using namespace std::string_literals;

namespace {

// The demangled names of the symbols `program` (build/bin) defines, one a line.
std::string defined_symbols(const std::string& program) {
  const std::string cmd = "nm -C --defined-only '"s + ISOLAYER_BIN_DIR + "/" + program + "' 2>&1";
  std::FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return {};
  std::string text;
  char buffer[1 << 16];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) text.append(buffer, n);
  const int status = ::pclose(pipe);
  EXPECT_EQ(status, 0) << cmd << ": " << text.substr(0, 500);
  return text;
}

// The first line of `symbols` containing `name`, or "" when none does.
std::string first_line_with(const std::string& symbols, const std::string& name) {
  const auto at = symbols.find(name);
  if (at == std::string::npos) return {};
  const auto begin = symbols.rfind('\n', at), end = symbols.find('\n', at);
  return symbols.substr(begin == std::string::npos ? 0 : begin + 1, end == std::string::npos ? end : end - begin - 1);
}

void expect_none_of(const std::string& program, const std::vector<std::string>& names) {
  const std::string symbols = defined_symbols(program);
  // A program that reads its inputs defines its own main and its artefact reader at least.
  ASSERT_NE(symbols.find(" main"), std::string::npos) << program << " has no symbol table to read";
  for (const auto& name : names) EXPECT_EQ(first_line_with(symbols, name), "") << program << " links " << name;
}

// What the field, fill, harmonic and slice stages compute with, none of which a later stage calls.
const std::vector<std::string> kEarlierAlgorithms = {"CGAL::", "isolayer::field::compute_field",
                                                     "isolayer::fill::", "isolayer::harmonic::",
                                                     "isolayer::slice::decompose"};

TEST(LinkGraph, PathReadsSliceWithoutTheDecomposition) {
  auto names = kEarlierAlgorithms;
  names.push_back("openvdb::");  // the path stage asks the surface trees, never the grid
  expect_none_of("isolayer-path", names);
}

TEST(LinkGraph, PostReadsPathAndSliceWithoutTheirAlgorithms) {
  auto names = kEarlierAlgorithms;
  names.push_back("isolayer::path::plan_patch");
  expect_none_of("isolayer-post", names);
}

TEST(LinkGraph, VerifyReadsTheGCodeAndThePartWithoutTheStagesThatMadeThem) {
  auto names = kEarlierAlgorithms;
  names.insert(names.end(), {"openvdb::", "isolayer::post::make_printer_files", "isolayer::post::plan_moves", "isolayer::post::search_route"});
  expect_none_of("isolayer-verify", names);
}

}  // namespace
