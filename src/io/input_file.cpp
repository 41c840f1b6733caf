#include "io/input_file.hpp"

#include <filesystem>

#include "core/error.hpp"

namespace greenpack {

void check_input_file(const std::string& path, const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);  // follows links: a loop or a dangling link fails here
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw Error(what + " " + path + " cannot be read: " + ec.message());
  if (!fs::exists(st)) {
    if (fs::is_symlink(fs::symlink_status(path, ec))) throw Error(what + " " + path + " is a link to nothing");
    throw Error(what + " " + path + " does not exist");
  }
  if (fs::is_directory(st)) throw Error(what + " " + path + " is a directory, not a file");
  if (!fs::is_regular_file(st)) throw Error(what + " " + path + " is not a regular file");
}

}  // namespace greenpack
