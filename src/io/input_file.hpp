#pragma once
// Every reader's first check: PATH names a regular file it can open. A directory, a missing
// file, a dangling link or a loop of links is an Error that names the path and what it is,
// instead of a stream that reads nothing or a library's exception text.
#include <string>

namespace greenpack {

// WHAT names the file's role for the message ("the response field", "contacts").
void check_input_file(const std::string& path, const std::string& what);

}  // namespace greenpack
