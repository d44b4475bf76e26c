// write_artefact_seeds DIR: one small valid artefact per schema, the artefact fuzzer's seeds.
#include <cstdio>

#include "artefact_seeds.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: write_artefact_seeds DIR\n");
    return 2;
  }
  std::filesystem::create_directories(argv[1]);
  for (const auto& p : isolayer::test::write_artefact_seeds(argv[1])) std::printf("%s\n", p.c_str());
  return 0;
}
