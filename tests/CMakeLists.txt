find_package(GTest REQUIRED)
include(GoogleTest)

# bopbop_test(NAME source...): a GoogleTest program on the engine, registered with CTest.
# Tests find models/ through BOPBOP_MODELS_DIR, loaded by support/reference_robot.hpp.
function(bopbop_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE bopbop_engine GTest::gtest_main bopbop_warnings)
  target_compile_definitions(${name} PRIVATE BOPBOP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(engine)
add_subdirectory(server)
add_subdirectory(figures)
add_subdirectory(web)
add_subdirectory(fuzz)

# The command line, end to end.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.sh $<TARGET_FILE:bopbop>)
