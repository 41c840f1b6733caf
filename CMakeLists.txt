cmake_minimum_required(VERSION 3.20)
project(greenpack VERSION 0.2.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GREENPACK_NATIVE "Tune for the build machine's CPU (-march=native)" ON)
option(GREENPACK_TESTS "Build the test suite" ON)
option(GREENPACK_BENCH "Build the benchmarks" ON)

# Bit-exactness against LAMMPS needs IEEE arithmetic with no contraction into FMA
# and no reassociation: every formula is evaluated in the order written.
# (-fno-math-errno only lets sqrt compile to the instruction; results are unchanged.)
add_compile_options(-Wall -Wextra -ffp-contract=off -fno-fast-math -fno-math-errno)
if(GREENPACK_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG QUIET)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

add_subdirectory(src)
add_subdirectory(apps)

include(GNUInstallDirs)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/greenpack/examples)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)  # beside README.md, as in the repository: its links hold
install(DIRECTORY results/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/results)  # the record docs/results.md is made from
install(FILES README.md CHANGELOG.md CITATION.cff LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
# the Python package, where Debian's python3 finds it under this prefix (lib/python3.X/dist-packages)
execute_process(COMMAND /usr/bin/python3 -c "import sys; print('python%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE GP_PYTHON OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE gp_py_rc)
if(gp_py_rc EQUAL 0)
  install(DIRECTORY python/greenpack DESTINATION lib/${GP_PYTHON}/dist-packages PATTERN "__pycache__" EXCLUDE)
endif()
if(GREENPACK_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GREENPACK_BENCH)
  add_subdirectory(bench)
endif()
