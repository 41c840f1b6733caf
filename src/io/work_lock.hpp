#pragma once
// One writer at a time: an exclusive flock on a lock file, held while this object (and so this
// process) lives. A second process asking for the same lock is refused at once with the
// holder's PID (written into the file) instead of mixing its files with the first's; it waits
// only for a holder about to let go (up to 2 s: the point of a sweep just killed).
// The lock goes with its process, a killed one too, so a lock file left by a dead process is
// simply taken over. The file is removed on release; a process that opened it just before is
// told by the inode check and opens the new one.
#include <string>

namespace greenpack {

class WorkLock {
 public:
  // WHAT names the work for the refusal: "the sweep directory out/demo", "the run directory R".
  WorkLock(const std::string& lock_file, const std::string& what);
  ~WorkLock();
  WorkLock(const WorkLock&) = delete;
  WorkLock& operator=(const WorkLock&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace greenpack
