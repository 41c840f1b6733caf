#include "io/staged_directory.hpp"

#include <fcntl.h>   // open, AT_FDCWD
#include <stdio.h>   // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "core/error.hpp"

namespace greenpack {

namespace fs = std::filesystem;

namespace {

const char* staging_tag = ".staging-";

// A staging directory's owner holds an exclusive lock on its sibling
// ".lock" file for as long as it lives; the lock goes with the process (a
// killed one too, zombies included), so a lock we can take means it is stale.
bool stale(const fs::path& staging) {
  const std::string lock = staging.string() + ".lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return true;  // no lock file: its owner died before taking it, or after committing
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

// FROM's files and folders into TO (which exists): hard links, so nothing is copied, and a file
// that the command then writes anew (a new name renamed over the link) leaves FROM's as it was
void copy_tree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(from); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path rel = it->path().lexically_relative(from), dest = to / rel;  // (fs::relative would follow links)
    if (it->is_symlink()) {
      // the link as it is (to a directory, a file, nothing or a loop), never followed
      fs::create_symlink(fs::read_symlink(it->path()), dest, ec);
      if (ec) throw Error("cannot copy the link " + it->path().string() + ": " + ec.message());
    } else if (it->is_directory()) {
      fs::create_directory(dest);
    } else {
      fs::create_hard_link(it->path(), dest, ec);
      if (ec) fs::copy_file(it->path(), dest);  // a file system without hard links
    }
    ec.clear();
  }
}

}  // namespace

void StagedDirectory::remove_leftovers(const std::string& parent, const std::string& name) {
  std::error_code ec;
  const std::string prefix = "." + name;
  std::vector<fs::path> leftovers;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(prefix, 0) != 0 || f.find(staging_tag) == std::string::npos) continue;
    if (!name.empty() && f.compare(prefix.size(), std::strlen(staging_tag), staging_tag) != 0) continue;
    leftovers.push_back(e.path());
  }
  for (const fs::path& e : leftovers) {
    const std::string f = e.string();
    const bool lock = f.ends_with(".lock"), aside = f.ends_with(".old");
    const fs::path owner = lock ? fs::path(f.substr(0, f.size() - 5)) : aside ? fs::path(f.substr(0, f.size() - 4)) : e;
    if (!stale(owner)) continue;
    if (lock) {
      if (!fs::exists(owner)) fs::remove(e, ec);  // its directory is gone (committed, or removed below)
      continue;
    }
    if (aside) {
      // an old run set aside by a process killed between its two renames goes back in place
      const std::string base = e.filename().string();
      const fs::path target = fs::path(parent) / base.substr(1, base.find(staging_tag) - 1);
      if (!fs::exists(target)) {
        fs::rename(e, target, ec);
        continue;
      }
    }
    fs::remove_all(e, ec);
    if (!aside) fs::remove(owner.string() + ".lock", ec);
  }
}

namespace {
// TARGET as an absolute path with its links resolved (a run directory named through a link is
// the directory it points to: staged, locked and replaced there, the link left as it is)
fs::path resolved(const std::string& target) {
  fs::path t = fs::absolute(fs::path(target)).lexically_normal();
  if (!t.has_filename()) t = t.parent_path();  // "dir/" names dir
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(t, ec);
  return ec ? t : c;
}
}  // namespace

std::string StagedDirectory::lock_path(const std::string& target) {
  const fs::path t = resolved(target);
  return (t.parent_path() / ("." + t.filename().string() + ".lock")).string();
}

StagedDirectory::StagedDirectory(const std::string& target, Start start) {
  const fs::path t = resolved(target);
  target_ = t.string();
  const fs::path parent = t.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw Error("cannot create the directory " + parent.string() + ": " + ec.message());
  if (fs::exists(t) && !fs::is_directory(t)) throw Error(target + " exists and is not a directory");
  target_lock_ = std::make_unique<WorkLock>(lock_path(target), "the directory " + target);
  // a directory the user cannot write is not replaced behind its back (the swap needs only the
  // parent's permission, but the old contents could then not be removed)
  if (start == Start::copy_of_target && fs::is_directory(t) && ::access(t.c_str(), W_OK) != 0)
    throw Error("cannot write in " + target + " (" + std::strerror(errno) + "): nothing was changed");
  const std::string prefix = "." + t.filename().string() + staging_tag;
  staging_ = (parent / (prefix + std::to_string(getpid()))).string();
  const std::string lock = staging_ + ".lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    throw Error("cannot write in " + parent.string() + " (creating " + lock + ": " + std::strerror(errno) + ")");
  remove_leftovers(parent.string(), t.filename().string());
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw Error("cannot write in " + parent.string() + " (creating " + staging_ + ": " +
                (ec ? ec.message() : std::string("it already exists")) + ")");
  if (start == Start::copy_of_target && fs::is_directory(t)) {
    try {
      copy_tree(t, staging_);
    } catch (...) {
      // the destructor does not run for a constructor that throws
      fs::remove_all(staging_, ec);
      fs::remove(staging_ + ".lock", ec);
      ::close(lock_fd_);
      throw;
    }
  }
}

StagedDirectory::~StagedDirectory() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
  fs::remove(staging_ + ".lock", ec);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void StagedDirectory::commit() {
  std::error_code ec;
  if (fs::exists(target_)) {
    // one atomic step: the target now holds the new run, staging_ the old one
    if (renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
      const int err = errno;
      if (err != EINVAL && err != ENOSYS)
        throw Error("cannot replace " + target_ + " with " + staging_ + ": " + std::strerror(err));
      // a file system without exchange: two renames (a kill between them leaves the old run
      // aside, whole, and the next run into the same target puts it back)
      const std::string aside = staging_ + ".old";
      fs::rename(target_, aside, ec);
      if (ec) throw Error("cannot move " + target_ + " aside: " + ec.message());
      fs::rename(staging_, target_, ec);
      if (ec) throw Error("cannot rename " + staging_ + " to " + target_ + ": " + ec.message());
      committed_ = true;
      fs::remove_all(aside, ec);
      return;
    }
    committed_ = true;
    fs::remove_all(staging_, ec);  // the old contents
    return;
  }
  fs::rename(staging_, target_, ec);
  if (ec) throw Error("cannot rename " + staging_ + " to " + target_ + ": " + ec.message());
  committed_ = true;
}

}  // namespace greenpack
