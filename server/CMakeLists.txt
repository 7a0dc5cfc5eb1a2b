# The bopbop executable: subcommand dispatch over a library the tests and benchmarks link too.
add_library(bopbop_app STATIC cli.cpp commands.cpp sweep_runner.cpp)
target_include_directories(bopbop_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_app PUBLIC bopbop_engine Threads::Threads PRIVATE bopbop_warnings)
target_compile_definitions(bopbop_app PRIVATE BOPBOP_DEFAULT_MODELS="${PROJECT_SOURCE_DIR}/models")

add_executable(bopbop main.cpp)
target_link_libraries(bopbop PRIVATE bopbop_app bopbop_warnings)
