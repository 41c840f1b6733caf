# Run at every build (a custom target, see src/CMakeLists.txt): writes OUT, the commit the binary is
# built from (`git describe --always --dirty`, "unknown" outside a git checkout), and touches it only
# when the commit changed, so that an unchanged tree rebuilds nothing.
set(commit "unknown")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${SRC}/.git")
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT commit)
    set(commit "unknown")
  endif()
endif()
set(text "// generated at build time by cmake/build_commit.cmake\n#include \"core/build_commit.hpp\"\nnamespace greenpack {\nconst char* build_commit() { return \"${commit}\"; }\n}\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
