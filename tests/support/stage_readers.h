#pragma once
// Every stage's artefact reader, by the artefact it reads: what the stage-reader fuzzer and the
// CSR tests feed damaged but well-formed artefacts to.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace isolayer::test {

struct StageReader {
  std::string artefact;                                 // its schema ("fill")
  std::function<void(const std::filesystem::path&)> read;  // reads the file whole, as the next stage does
};

const std::vector<StageReader>& stage_readers();

}  // namespace isolayer::test
