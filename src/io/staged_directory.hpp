#pragma once
// A directory written whole or not at all. Every file of a run goes into a
// fresh staging directory beside the target (".NAME.staging-PID"); commit()
// puts it in place in one rename -- an atomic exchange when the target
// exists -- and then removes the old contents. A process killed at any
// moment leaves the target as it was (complete old run, or none) or complete
// and new; never a mixture. Staging directories of dead processes (their
// ".lock" is no longer held) are removed by the next StagedDirectory for the
// same target.
//
// One process at a time writes a target: the constructor takes the lock ".NAME.lock" beside it
// (io/work_lock.hpp) and refuses, naming the holder's PID, while another process holds it.
// Start::copy_of_target begins the staging directory as a copy of the target (hard links where
// the file system allows, copies elsewhere), for commands that change part of a directory
// (`greenpack cg` and `analyze` on a run): they write into the copy, and the directory changes
// as a whole at commit() or not at all.
#include <memory>
#include <string>

#include "io/work_lock.hpp"

namespace greenpack {

class StagedDirectory {
 public:
  enum class Start { empty, copy_of_target };
  // Creates the staging directory now, so an unwritable place fails before any work.
  explicit StagedDirectory(const std::string& target, Start start = Start::empty);
  ~StagedDirectory();  // removes the staging directory unless committed
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Removes the leftovers of killed runs in PARENT: all of them, or only
  // those for the target NAME (an old run set aside is put back when its
  // target is missing).
  static void remove_leftovers(const std::string& parent, const std::string& name = "");

  // The lock file that guards TARGET (".NAME.lock" beside it, after links are resolved): what
  // another command that writes into a run directory (the report) takes too.
  static std::string lock_path(const std::string& target);

  const std::string& path() const { return staging_; }
  const std::string& target() const { return target_; }
  void commit();

 private:
  std::unique_ptr<WorkLock> target_lock_;  // first: held from before the staging directory exists to after commit
  std::string target_, staging_;
  bool committed_ = false;
  int lock_fd_ = -1;  // flock held on STAGING.lock while this process lives
};

}  // namespace greenpack
