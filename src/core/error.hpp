#pragma once
// One exception type for every user-facing error: the message names the
// offending key, value or file and what is allowed.
#include <stdexcept>
#include <string>
#include <utility>

namespace greenpack {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The simulation left the physical state space (a non-finite position,
// velocity or force, or contacts overlapping by more than half the sum of
// their radii): its results mean nothing. Exit status 6 on the command line.
struct DivergenceError : Error {
  using Error::Error;
};

// The response field holds no response: zero, or below the round-off of the stresses it is the
// difference of. There is nothing to classify, and any theta_mu or xi_mu from it would be noise
// said as a result. Exit status 7 on the command line.
struct NoResponseError : Error {
  explicit NoResponseError(const std::string& message, std::string why = "no_response")
      : Error(message), kind(std::move(why)) {}
  std::string kind;  // run.json's error.kind: no_response, or no_layer_scanned (nothing the scan can read)
};

}  // namespace greenpack
