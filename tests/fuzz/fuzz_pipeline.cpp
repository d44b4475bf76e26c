// libFuzzer target: the pipeline file and --set parsers and the parameter checks. The input
// is a pipeline file (first byte even) or, one a line, --set overrides of the built-in
// pipeline (first byte odd); then every section is resolved against [process]'s specs and
// a table of every kind of spec. Only InputError may come out.
#include <sstream>

#include "error.h"
#include "fuzz_input.h"
#include "params.h"
#include "process_params.h"

namespace {

const std::vector<isolayer::ParamSpec>& specs_of_every_kind() {
  using namespace isolayer;
  static const std::vector<ParamSpec> specs = {
      number_param("thickness_mm", 0.5, 0.0, 10.0, "mm", "a number", true),
      optional_number_param("cut_z", -100, 100, "mm", "an optional number", true),
      integer_param("iterations", 3, 1, 10, "an integer"),
      bool_param("enabled", true, "a boolean"),
      choice_param("method", "heat", {"heat", "exact"}, "a choice"),
      list_param("rotate_deg", {0, 0, 0}, 3, "deg", "a list"),
      list_param("levels_mm", {}, 0, "mm", "a list of any length", 0.0, 1e3, true),
  };
  return specs;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace isolayer;
  if (size == 0) return 0;
  try {
    PipelineConfig config;
    if (data[0] % 2 == 0) {
      config = load_pipeline(fuzz::input_file(data + 1, size - 1, "pipeline.toml"), {});
    } else {
      std::vector<std::string> overrides;
      std::istringstream lines(std::string(reinterpret_cast<const char*>(data + 1), size - 1));
      for (std::string line; std::getline(lines, line);) overrides.push_back(line);
      config = load_pipeline({}, overrides);
    }
    for (const auto& [section, _] : config.sections) {
      if (section == kProcessSection)
        (void)resolve_process_params(config);
      else
        (void)resolve_params(config, section, specs_of_every_kind()).canonical();
    }
  } catch (const InputError&) {
  }
  return 0;
}
