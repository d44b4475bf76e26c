// Corrupted artefacts: a byte flipped anywhere in a file, or the file cut short, is either
// detected on read (an InputError: the runner then rebuilds the file) or changes nothing that
// is read (a byte HDF5 does not use). Never a different value, never another kind of error.
// HDF5 1.10 itself can crash (or, under AddressSanitizer, be caught misusing memory) on a
// damaged file, so each read runs in a child process, as the runner's checks do
// (run::run_isolated): a crash there means "not trusted, rebuilt", also an accepted outcome.
// Run on one small valid artefact per schema (tests/support/artefact_seeds.h).
#include <gtest/gtest.h>

#include <map>

#include "artefact_seeds.h"
#include "child_process.h"
#include "cli.h"
#include "error.h"
#include "h5file.h"

using namespace isolayer;
namespace fs = std::filesystem;

namespace {

// Everything a stage can read from an artefact: the root attributes and every dataset.
struct Contents {
  std::vector<std::pair<std::string, std::string>> attributes;
  std::map<std::string, std::vector<double>> doubles;
  std::map<std::string, std::vector<std::int64_t>> ints;
  bool operator==(const Contents&) const = default;
};

// Opens, validates and reads the file; an InputError propagates.
Contents read_all(const fs::path& path, const std::string& artefact) {
  const h5::Reader r(path);
  r.validate(artefact);
  Contents c;
  c.attributes = r.attributes("");
  for (const auto& info : r.datasets()) {
    if (info.dtype == h5::DType::Float64)
      c.doubles[info.path] = r.read_doubles(info.path).data;
    else
      c.ints[info.path] = r.read_ints(info.path).data;
  }
  return c;
}

enum class Outcome { Detected, Harmless, Undetected, OtherError, CrashedInHdf5 };

Outcome outcome_here(const fs::path& path, const std::string& artefact, const Contents& good, std::string& detail) {
  try {
    return read_all(path, artefact) == good ? Outcome::Harmless : Outcome::Undetected;
  } catch (const InputError&) {
    return Outcome::Detected;
  } catch (const std::exception& e) {
    detail = e.what();
    return Outcome::OtherError;
  }
}

// The outcome of reading `path`, in a child process.
Outcome outcome(const fs::path& path, const std::string& artefact, const Contents& good, std::string& detail) {
  const auto answer = run::run_isolated([&]() -> std::optional<std::string> {
    std::string d;
    const Outcome o = outcome_here(path, artefact, good, d);
    return std::to_string(static_cast<int>(o)) + d;
  });
  if (!answer || answer->starts_with("crashed: ")) return Outcome::CrashedInHdf5;
  detail = answer->substr(1);
  return static_cast<Outcome>((*answer)[0] - '0');
}

void PrintTo(Outcome o, std::ostream* os) {
  const char* names[] = {"detected", "harmless", "undetected", "another error", "crashed in HDF5"};
  *os << names[static_cast<int>(o)];
}

class Corruption : public testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(Corruption, FlippedBytesAreDetectedOrHarmless) {
  const std::string artefact = GetParam();
  const fs::path dir = test::temp_dir("corrupt");
  test::write_artefact_seeds(dir);
  const fs::path good_path = dir / (artefact + ".h5");
  ASSERT_TRUE(fs::exists(good_path)) << "no seed for " << artefact;
  const Contents good = read_all(good_path, artefact);
  const std::string bytes = test::read_text(good_path);
  std::map<Outcome, int> counts;
  // 300 bytes spread over the file (an odd stride, so every field of HDF5's layout is hit).
  for (std::size_t at = 0; at < bytes.size(); at += bytes.size() / 300 | 1) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    const fs::path p = dir / "flipped.h5";
    test::write_text(p, bad);
    std::string detail;
    const Outcome o = outcome(p, artefact, good, detail);
    ++counts[o];
    EXPECT_NE(o, Outcome::Undetected) << "byte " << at << " of " << bytes.size() << " changed what is read, unseen";
    EXPECT_NE(o, Outcome::OtherError) << "byte " << at << ": " << detail;
  }
  EXPECT_GT(counts[Outcome::Detected], 0);
  RecordProperty("detected", counts[Outcome::Detected]);
  RecordProperty("harmless", counts[Outcome::Harmless]);
  RecordProperty("crashed_in_hdf5", counts[Outcome::CrashedInHdf5]);
}

TEST_P(Corruption, TruncatedFilesAreDetected) {
  const std::string artefact = GetParam();
  const fs::path dir = test::temp_dir("truncated");
  test::write_artefact_seeds(dir);
  const std::string bytes = test::read_text(dir / (artefact + ".h5"));
  for (std::size_t keep : {std::size_t{0}, std::size_t{7}, bytes.size() / 4, bytes.size() / 2, bytes.size() - 1}) {
    const fs::path p = dir / "cut.h5";
    test::write_text(p, bytes.substr(0, keep));
    EXPECT_THROW((void)read_all(p, artefact), InputError) << "cut to " << keep << " of " << bytes.size() << " bytes";
  }
}

INSTANTIATE_TEST_SUITE_P(EverySchema, Corruption, testing::ValuesIn(test::schema_names()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });
