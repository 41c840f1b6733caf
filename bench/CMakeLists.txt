add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE greenpack)
set_target_properties(engine_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
