#pragma once
// One writer per run folder. `isolayer run`, `isolayer verify` and a stage executable run
// alone each hold an exclusive lock on DIR/.isolayer.lock for as long as they write into DIR,
// so that two runs never mix their artefacts in one folder (issue 17). The lock is flock(2)
// on that file: the operating system releases it when its process dies, however it dies, so a
// lock is never left held by a killed run; the file keeps the holder's pid, host and start
// time for the message that refuses a second run.
#include <filesystem>
#include <string>

namespace isolayer {

inline constexpr const char* kFolderLockName = ".isolayer.lock";

class FolderLock {
 public:
  // Takes the lock on `dir` (which must exist). When the lock file holds the record of a
  // process that is gone without releasing it (killed), the lock is taken over and
  // `took_over` says whose it was, in one line. When this process's parent holds the lock
  // and has shared it (share_with_children), nothing is taken: the child works under it.
  // @param dir the run folder
  // @throw InputError naming the folder and the holder (pid, host, start time) when another
  //        live process holds it, or naming the folder and the operating system's reason when
  //        the lock file cannot be made (an unwritable folder)
  explicit FolderLock(const std::filesystem::path& dir);
  // Releases the lock and removes the lock file (nothing of the run is left behind by it).
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

  // Lets the child processes started from now on (the stage executables of a run) work under
  // this lock: the descriptor is inherited and its number passed in the environment.
  void share_with_children();

  // One line when a stale lock was taken over, else empty.
  const std::string& took_over() const { return took_over_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
  bool owner_ = false;  // false: working under the parent's lock
  bool shared_ = false;
  std::string took_over_;
};

}  // namespace isolayer
