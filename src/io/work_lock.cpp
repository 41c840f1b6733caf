#include "io/work_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "core/error.hpp"

namespace greenpack {

WorkLock::WorkLock(const std::string& lock_file, const std::string& what) : path_(lock_file) {
  // a holder that is on its way out (the point of a sweep just killed, which dies with it) lets go
  // within moments: the lock is asked for again for up to this long before the refusal
  constexpr int patience_ms = 2000, poll_ms = 50;
  int waited_ms = 0;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    // O_CLOEXEC: the programs this process starts (a sweep's points, LAMMPS) do not hold it
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw Error("cannot write in the directory of " + path_ + " (creating the lock file: " + std::strerror(errno) + ")");
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      if (waited_ms < patience_ms) {
        ::close(fd);
        ::usleep(poll_ms * 1000);
        waited_ms += poll_ms;
        continue;
      }
      char buf[32] = {};
      const ssize_t got = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      std::string pid = got > 0 ? std::string(buf, std::size_t(got)) : std::string();
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      throw Error(what + " is being written by another greenpack process (" + (pid.empty() ? "PID unknown" : "PID " + pid) +
                  ", holding " + path_ + "); wait for it to end or stop it, then run again");
    }
    // the file may have been removed (by a holder releasing it) between our open and our lock
    struct stat held {}, now {};
    if (::fstat(fd, &held) != 0 || ::stat(path_.c_str(), &now) != 0 || held.st_ino != now.st_ino || held.st_dev != now.st_dev) {
      ::close(fd);
      continue;
    }
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != ssize_t(pid.size())) {
      // the PID is only for the message; the lock holds without it
    }
    fd_ = fd;
    return;
  }
  throw Error("cannot take the lock " + path_ + " (it keeps being replaced)");
}

WorkLock::~WorkLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still held: a waiter then sees another inode and starts again
  ::close(fd_);
}

}  // namespace greenpack
