#pragma once
// One exception type for every user-facing error: the message names the
// offending key, value or file and what is allowed.
#include <stdexcept>
#include <string>

namespace greenpack {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace greenpack
