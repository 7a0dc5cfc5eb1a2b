# The transport against the real server: each test starts `bopbop serve` on a free loopback port
# (--port 0), talks HTTP and WebSocket to it from Python's standard library (tests/support), and
# stops it.
foreach(name serving static_encoding limits access stream)
  add_test(NAME http_${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(http_${name} PROPERTIES ENVIRONMENT "${server_test_env}" TIMEOUT 300)
endforeach()

# The built page (BOPBOP_WEB), which `bopbop serve` serves with no --web.
if(BOPBOP_WEB)
  add_test(NAME http_bundle COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_bundle.py)
  set_tests_properties(http_bundle PROPERTIES ENVIRONMENT "${server_test_env};BOPBOP_WEB_BUILT=${BOPBOP_WEB_DEFAULT}"
                       TIMEOUT 300)
endif()

# CachedBody, the cache of GET /api/figures, on its own.
bopbop_test(test_cached_body test_cached_body.cpp)
target_link_libraries(test_cached_body PRIVATE bopbop_http)
