#include "provenance.h"

#include <hdf5.h>

#include "h5file.h"
#include "hash.h"

namespace isolayer {

std::string input_identity(const std::filesystem::path& input) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(input, ec) && H5Fis_hdf5(input.c_str()) > 0) {
    const h5::Reader r(input);
    if (auto h = r.string_attribute("", h5::kAttrContentHash)) return "artefact:" + *h;
  }
  return "file:" + hex64(hash_file(input));
}

std::string inputs_hash(const std::vector<std::filesystem::path>& inputs) {
  std::string all;
  for (const auto& i : inputs) all += input_identity(i) + '\n';
  return hex64(hash_text(all));
}

std::string params_text(const Params& process, const Params& stage, const std::vector<Params>& also) {
  std::string text = process.canonical() + stage.canonical();
  for (const Params& p : also) text += p.canonical();
  return text;
}

std::string params_hash(const Params& process, const Params& stage, const std::vector<Params>& also) {
  return hex64(hash_text(params_text(process, stage, also)));
}

}  // namespace isolayer
