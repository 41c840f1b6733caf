#pragma once
// The mu x F_app grid of a sweep: its points, their directory names, and the
// state of a point's directory. A point is identified by the hash of every
// key that can change its result (Config::result_hash, recorded in its
// run.json as "point_hash"): a finished directory is reused only when the
// hashes match.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "records/run_record.hpp"

namespace greenpack {

struct SweepPoint {
  double friction = 0, force = 0;
  std::string name;  // directory under SWEEP_DIR/points
  std::string hash;  // point_hash of its configuration (empty: not known)
};

// Every force x every friction, forces outermost. Names use the shortest
// decimal text that reads back as the same double, so distinct values never
// share a directory.
std::vector<SweepPoint> sweep_grid(const std::vector<double>& frictions, const std::vector<double>& forces);

enum class PointState {
  missing,   // no run.json (never run, or killed: a run writes its directory whole at the end)
  failed,    // run.json records an error (e.g. a diverged simulation): run it again
  unreadable,  // run.json is there but is no run record (not valid JSON, e.g. cut short, or a key missing or mistyped):
               // not a result; a sweep sets the directory aside in stale/ and runs the point again
  stale,     // finished with another configuration (point_hash differs), or by an older greenpack (another run-record schema)
  finished,  // finished with this configuration
};
// `hash` empty: any finished run counts as finished. RUN receives the record of a finished or
// stale point (for a stale one of an older schema: nothing); WHY, for a stale, failed or
// unreadable point, says what makes it so.
PointState point_state(const std::string& dir, const std::string& hash, RunRecord* run = nullptr, std::string* why = nullptr);

// The points of the sweep in SWEEP_DIR as its sweep.json lists them (with
// their hashes); without sweep.json, every directory under points/.
std::vector<SweepPoint> recorded_grid(const std::string& sweep_dir);

}  // namespace greenpack
