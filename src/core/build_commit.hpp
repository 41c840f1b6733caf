#pragma once
// The commit this binary was built from: `git describe --always --dirty` at build time (not at
// configure time), "unknown" outside a git checkout. Defined in a file generated at every build
// (cmake/build_commit.cmake), so only that file recompiles when the commit changes.
namespace greenpack {
const char* build_commit();
}
