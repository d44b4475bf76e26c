// libFuzzer target: the artefact reader (HDF5 underneath) on arbitrary bytes: open, validate
// against every schema, read provenance, attributes and every dataset. A damaged file must
// give an InputError (the runner then rebuilds it); a crash, a huge allocation from a
// damaged shape, a leak or undefined behaviour is a finding. (HDF5 itself is not
// instrumented for coverage, so mutations are guided by isolayer's side of the reader.)
#include "artefact_seeds.h"
#include "error.h"
#include "fuzz_input.h"
#include "h5file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace isolayer;
  static const std::vector<std::string> schemas = test::schema_names();
  try {
    const h5::Reader r(fuzz::input_file(data, size, "artefact.h5"));
    (void)r.provenance();
    (void)r.attributes("");
    for (const auto& s : schemas) {
      try {
        r.validate(s);
      } catch (const InputError&) {
      }
    }
    for (const auto& info : r.datasets()) {
      if (info.dtype == h5::DType::Float64)
        (void)r.read_doubles(info.path);
      else
        (void)r.read_ints(info.path);
    }
  } catch (const InputError&) {
  }
  return 0;
}
