#pragma once
// Errors that decide a stage's exit status (docs/DESIGN.md, "Command line"):
// InputError -> exit 2 with its one-line message; anything else -> internal failure.
#include <stdexcept>
#include <string>

namespace isolayer {

// Bad input or bad parameters. The message is one line that names the file or the key
// and the problem; it is printed as it is.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The plan was written but fails its verification (or has unresolved collisions): the
// artefacts stand, the summary and report.json say where, and the exit status is 3.
class PlanRejected : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The operating system refused to write (or read) a file: the disk is full, a quota or a
// file-size limit is reached, an I/O error. Not bad input and not a bug: the message is one
// line naming the file and the system's reason ("No space left on device"); the exit status
// is that of an internal failure (docs/DESIGN.md allows no other), the message says which.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitPlanRejected = 3;

}  // namespace isolayer
