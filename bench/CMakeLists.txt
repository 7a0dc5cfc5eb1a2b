find_package(benchmark REQUIRED)
add_executable(bench_engine bench_engine.cpp)
target_link_libraries(bench_engine PRIVATE bopbop_study benchmark::benchmark bopbop_warnings)
target_compile_definitions(bench_engine PRIVATE BOPBOP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_include_directories(bench_engine PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The largest push each controller recovers from, by phase (docs/online.md, "Balance"): a study
# printed as a table, not a Google Benchmark.
add_executable(push_recovery push_recovery.cpp)
target_link_libraries(push_recovery PRIVATE bopbop_engine bopbop_warnings)
target_compile_definitions(push_recovery PRIVATE BOPBOP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_include_directories(push_recovery PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# The online stage and the Director (engine only: no server code).
add_executable(bench_online bench_online.cpp)
target_link_libraries(bench_online PRIVATE bopbop_engine benchmark::benchmark bopbop_warnings)
target_compile_definitions(bench_online PRIVATE BOPBOP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_include_directories(bench_online PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# Recording: its cost to the Director's loop, and writing 60 s as MCAP (docs/performance.md, "Recordings").
add_executable(bench_record bench_record.cpp)
target_link_libraries(bench_record PRIVATE bopbop_api benchmark::benchmark bopbop_warnings)
target_compile_definitions(bench_record PRIVATE BOPBOP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_include_directories(bench_record PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
