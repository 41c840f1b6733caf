find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(greenpack_tests
  test_contact_law.cpp
  test_conservation.cpp
  test_contact_list.cpp
  test_packing.cpp
  test_determinism.cpp
  test_engine_reference.cpp
  test_config.cpp
  test_lammps.cpp
  test_lammps_engine.cpp
  test_protocol.cpp
  test_run_cli.cpp
  test_cg.cpp
  test_cg_files.cpp
  test_analysis.cpp
  test_sweep.cpp
  test_report.cpp
  test_hostile_io.cpp
  test_hostile_table.cpp
  test_collapse.cpp
  test_sliding.cpp
  test_reliability.cpp
  test_dilatation.cpp
  test_point_force.cpp
  test_symmetry.cpp
  test_run_record.cpp
)
target_link_libraries(greenpack_tests PRIVATE greenpack GTest::gtest_main)
target_compile_definitions(greenpack_tests PRIVATE GREENPACK_CLI="$<TARGET_FILE:greenpack_cli>" GREENPACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(greenpack_tests greenpack_cli)
# Labels: every test has exactly one. `ctest -L unit` runs the library's tests alone (seconds);
# lammps needs the `lmp` binary, chromium the browser, e2e runs the greenpack program itself.
# A test not named below is a unit test.
set(GP_TESTS_LAMMPS "Lammps.*:LammpsEngine.*:Protocol.BackgroundStressMatchesLammps:ConvertCli.*")
set(GP_TESTS_CHROMIUM "Report.TinySweepRendersEveryFigureAndLoadsInChromium")
string(CONCAT GP_TESTS_E2E "RunCli.*:CgCli.*:Cli.*:Sweep.*:AnalysisRuns.*:Report.PowerLaw*:Report.Sliding*:Report.FiguresHave*:Report.OneRun*"
    ":Reliability.RerunSweep*:Reliability.PointNames*:Reliability.KilledOverwrite*:Reliability.RunRefuses*"
    ":Reliability.DivergedSimulations*:Reliability.RestartApplies*:Reliability.UsageErrors*"
    ":Symmetry.RunRecordsTheSymmetry*:Symmetry.RunOnTheWedge*:Sliding.RunDirectoryHoldsTheRecord"
    ":Sliding.SimulateReportsTheRecord*:Dilatation.NoSlipRunMatchesTheReference:Analysis.BadParametersNameTheKey"
    ":HostileIo.NpyInCAndFortranOrder*:HostileIo.HostileSweepPath*:HostileIo.SummaryAndReport*"
    ":HostileIo.TwoHundredRandomCorruptions*:HostileIo.CorruptPackingCache*:HostileTable.*"
    ":PointForce.NoSlip*:PointForce.Inputs*")
foreach(label lammps chromium e2e unit)
  if(label STREQUAL "unit")
    set(filter "*-${GP_TESTS_LAMMPS}:${GP_TESTS_CHROMIUM}:${GP_TESTS_E2E}")
  else()
    string(TOUPPER ${label} up)
    set(filter "${GP_TESTS_${up}}")
  endif()
  gtest_discover_tests(greenpack_tests TEST_FILTER "${filter}" DISCOVERY_TIMEOUT 60
    # ctest runs tests side by side on few cores: idle OpenMP threads must sleep,
    # not spin against the other test's threads.
    PROPERTIES TIMEOUT 300 LABELS ${label} ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endforeach()
# the partition holds: as many tests as the program has, each under one label
add_test(NAME TestLabels.EveryTestHasExactlyOneLabel
         COMMAND ${CMAKE_COMMAND} -DTESTS=$<TARGET_FILE:greenpack_tests> -DBUILD=${CMAKE_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_labels.cmake)
set_tests_properties(TestLabels.EveryTestHasExactlyOneLabel PROPERTIES LABELS unit)
# the Python package (python/greenpack) against real small runs of this build, by pytest
add_test(NAME Python.Package COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_SOURCE_DIR}/python/tests)
set_tests_properties(Python.Package PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "GREENPACK=$<TARGET_FILE:greenpack_cli>")
