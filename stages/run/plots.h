#pragma once
// The PNG plots of a run directory (tools/plots.py, compiled in so that an installed binary
// needs no source tree): HT histograms curved against planar (Fig. 27), thickness per layer,
// the layers and the field on the part. Runs on Debian's /usr/bin/python3 with
// python3-matplotlib and python3-h5py.
#include <filesystem>
#include <string_view>

namespace isolayer::run {

// The text of tools/plots.py.
std::string_view plots_script();

// Writes the PNG files into `dir` from its artefacts, listing them on standard output unless
// `quiet`; returns the script's exit status
// (2 when the directory holds none of the artefacts it plots). Throws std::runtime_error
// when there is no /usr/bin/python3.
int make_plots(const std::filesystem::path& dir, bool quiet = false);

}  // namespace isolayer::run
