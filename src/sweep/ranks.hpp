#pragma once
// The ranks of an mpirun, read from OpenMPI's environment: enough to share
// the points of a sweep (point i to rank i mod size) without linking MPI.
#include <algorithm>
#include <cstdlib>
#include <string>

namespace greenpack {

struct Ranks {
  int rank = 0, size = 1, local_size = 1;
  std::string job;
};

inline Ranks mpi_ranks() {
  Ranks r;
  auto env = [](const char* k) { const char* v = std::getenv(k); return v ? std::string(v) : std::string(); };
  if (!env("OMPI_COMM_WORLD_SIZE").empty()) {
    r.size = std::max(1, std::atoi(env("OMPI_COMM_WORLD_SIZE").c_str()));
    r.rank = std::atoi(env("OMPI_COMM_WORLD_RANK").c_str());
    r.local_size = std::max(1, std::atoi(env("OMPI_COMM_WORLD_LOCAL_SIZE").c_str()));
    r.job = env("PMIX_NAMESPACE").empty() ? env("OMPI_MCA_ess_base_jobid") : env("PMIX_NAMESPACE");
  }
  return r;
}

}  // namespace greenpack
