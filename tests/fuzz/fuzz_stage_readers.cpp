// libFuzzer target: every stage's artefact reader on artefacts that pass their schema and their
// checksums but hold whatever the input says: the first byte picks the reader, the next ones
// the size of each symbolic dimension (0 to 5), then the values (integers -2 to 13, so that
// offsets and indices are now consistent, now not; numbers in [-4, 28)). A reader must take
// such a file or refuse it with an InputError (the stage's exit 2); a crash, another
// exception, an out-of-bounds read (AddressSanitizer) or undefined behaviour is a finding.
#include "artefact_seeds.h"
#include "error.h"
#include "fuzz_input.h"
#include "stage_readers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace isolayer;
  if (size == 0) return 0;
  std::size_t at = 1;
  const auto& reader = test::stage_readers()[data[0] % test::stage_readers().size()];
  const auto content = test::content_from_bytes([&]() -> unsigned { return at < size ? data[at++] : 0u; }, 6, false);
  const auto file = fuzz::input_file(nullptr, 0, reader.artefact + ".h5");
  test::write_artefact(file, reader.artefact, content);
  try {
    reader.read(file);
  } catch (const InputError&) {
  }
  return 0;
}
