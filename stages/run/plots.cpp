#include "plots.h"

#include <stdexcept>
#include <string>

#include "child_process.h"

namespace isolayer::run {

int make_plots(const std::filesystem::path& dir, bool quiet) {
  // Debian's interpreter, not whichever python3 is first on PATH: the packages are Debian's.
  const std::filesystem::path python = "/usr/bin/python3";
  std::error_code ec;
  if (!std::filesystem::exists(python, ec))
    throw std::runtime_error("plots need " + python.string() + " with python3-matplotlib and python3-h5py (tools/setup installs them)");
  std::vector<std::string> args = {"-c", std::string(plots_script()), dir.string()};
  if (quiet) args.push_back("--quiet");
  return run_child(python, args, false).exit_status;
}

}  // namespace isolayer::run
