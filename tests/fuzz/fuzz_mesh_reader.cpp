// libFuzzer target: the mesh readers and validation (read_solid) on arbitrary bytes, under
// each of the four extensions. A bad file must give an InputError (exit 2 for a user);
// anything else escaping, a crash, a leak or undefined behaviour is a finding.
#include "error.h"
#include "fuzz_input.h"
#include "log.h"
#include "mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  isolayer::set_log_quiet(true);
  for (const char* name : {"part.stl", "part.obj", "part.ply", "part.off"}) {
    try {
      (void)isolayer::read_solid(isolayer::fuzz::input_file(data, size, name));
    } catch (const isolayer::InputError&) {
    }
  }
  return 0;
}
