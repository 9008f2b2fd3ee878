// An output folder (a run folder or a sweep folder) held by one process at a time.
//
// RunFolderLock takes an advisory lock (flock(2)) on DIR/.slung.lock and writes its pid there, so
// a second slung on the same folder fails at once, naming the holder; the lock goes with the
// process, however it ends. Holding it, the folder's stale temporaries (NAME.tmp, NAME.tmp.PID.N
// left by a process that died) are removed, and so are the outputs of an earlier run there: a
// run that is then killed leaves no complete-looking file from someone else.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace slung::io {

// A bad output path (exit 2): it names a file, cannot be made, or is held by another process.
class OutputPathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RunFolderLock {
 public:
  // Creates dir (and its parents) and locks it; throws OutputPathError ("DIR: in use by another
  // slung (pid N)", "DIR: exists and is not a folder", "cannot create DIR: reason").
  explicit RunFolderLock(const std::filesystem::path& dir);
  ~RunFolderLock();
  RunFolderLock(const RunFolderLock&) = delete;
  RunFolderLock& operator=(const RunFolderLock&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // Removes the listed files of an earlier run and every temporary in the folder (not in its
  // subfolders); returns how many files went.
  int clear(const std::vector<std::string>& outputs);

 private:
  std::filesystem::path dir_, file_;
  int fd_ = -1;
};

// A path for messages: at most about 80 characters (the middle elided).
std::string short_path(const std::string& p);

// The files of a run folder (LOGS.md) and of a sweep folder, cleared before a new run there.
const std::vector<std::string>& run_outputs();
const std::vector<std::string>& sweep_outputs();

}  // namespace slung::io
