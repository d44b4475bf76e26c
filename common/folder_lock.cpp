#include "folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <ctime>

#include "error.h"

namespace isolayer {
namespace {

// The environment variable through which a run tells its stage executables which descriptor
// holds its folder's lock.
constexpr const char* kLockFdVariable = "ISOLAYER_FOLDER_LOCK_FD";

std::string holder_record() {
  char host[256] = "?";
  ::gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = '\0';
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::localtime_r(&now, &tm);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S %z", &tm);
  return "pid " + std::to_string(::getpid()) + " on " + host + " since " + when;
}

std::string read_record(int fd) {
  char buf[512];
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s(buf, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s.find('\n') == std::string::npos ? s : s.substr(0, s.find('\n'));
}

bool same_file(int fd, const std::filesystem::path& file) {
  struct stat a {}, b {};
  return ::fstat(fd, &a) == 0 && ::stat(file.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// The descriptor a parent run shares, when it is the lock on `file`.
int inherited_lock(const std::filesystem::path& file) {
  const char* v = std::getenv(kLockFdVariable);
  if (!v || !*v) return -1;
  char* end = nullptr;
  const long fd = std::strtol(v, &end, 10);
  if (*end || fd < 0 || fd > 1 << 20) return -1;
  // Same open file description as the parent's: flock succeeds at once when it is the lock.
  if (!same_file(static_cast<int>(fd), file) || ::flock(static_cast<int>(fd), LOCK_EX | LOCK_NB) != 0) return -1;
  return static_cast<int>(fd);
}

}  // namespace

FolderLock::FolderLock(const std::filesystem::path& dir) : file_(dir / kFolderLockName) {
  const std::string name = dir.empty() ? "." : dir.string();
  if ((fd_ = inherited_lock(file_)) >= 0) return;
  // Loop: the holder removes the file as it releases it, so a lock won on a file that is no
  // longer at the path is no lock at all; open the new one.
  for (;;) {
    fd_ = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw InputError(name + ": cannot lock the run folder to write into it (" + std::strerror(errno) + ")");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string holder = read_record(fd_);
      ::close(fd_);
      fd_ = -1;
      if (err == EWOULDBLOCK)
        throw InputError(name + ": in use by another isolayer run (" + (holder.empty() ? "just starting" : holder) +
                         "); wait for it to end, or write into another folder");
      throw InputError(name + ": cannot lock the run folder (" + std::strerror(err) + ")");
    }
    if (same_file(fd_, file_)) break;
    ::close(fd_);
  }
  owner_ = true;
  // A record left behind is a holder that died without releasing (the OS released its lock).
  if (const std::string old = read_record(fd_); !old.empty())
    took_over_ = name + ": took over the lock of a run that is gone (" + old + ")";
  const std::string record = holder_record() + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, record.data(), record.size(), 0) != static_cast<ssize_t>(record.size())) {
    const int err = errno;
    ::unlink(file_.c_str());
    ::close(fd_);
    errno = err;
    throw InputError(name + ": cannot write the run folder's lock file " + file_.string() + " (" +
                     std::strerror(errno) + ")");
  }
}

FolderLock::~FolderLock() {
  if (!owner_) return;  // the parent's lock: it releases it (and LOCK_UN here would release it for the parent too)
  // Removed before it is released: whoever opened it meanwhile sees it gone and starts again.
  ::unlink(file_.c_str());
  ::close(fd_);
  if (shared_) ::unsetenv(kLockFdVariable);
}

void FolderLock::share_with_children() {
  const int flags = ::fcntl(fd_, F_GETFD);
  if (flags >= 0) ::fcntl(fd_, F_SETFD, flags & ~FD_CLOEXEC);
  shared_ = true;
  ::setenv(kLockFdVariable, std::to_string(fd_).c_str(), 1);
}

}  // namespace isolayer
