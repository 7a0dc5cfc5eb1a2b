# The tests mirror the sources: tests/engine, tests/http, tests/api, tests/study, tests/cli, the
# front end in a browser (tests/web), the fuzz targets (tests/fuzz) and the load tests
# (tests/load); tests/support holds what they share.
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

# What the Python tests of the real server are told (tests/support/bopbop_server.py).
set(server_test_env "BOPBOP=$<TARGET_FILE:bopbop>;WS_LOAD=$<TARGET_FILE:ws_load>;BOPBOP_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")

add_subdirectory(engine)
add_subdirectory(http)
add_subdirectory(api)
add_subdirectory(study)
add_subdirectory(cli)
add_subdirectory(web)
add_subdirectory(fuzz)
add_subdirectory(load)
if(BOPBOP_PYTHON)
  add_subdirectory(python)
endif()

# The dependency rule of docs/architecture.md: no file includes across it.
add_test(NAME layout_includes COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check-includes)
add_test(NAME check_includes_script COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_check_includes.py)
