# The transport against the real server: each test starts `bopbop serve` on a free loopback port
# (--port 0), talks HTTP and WebSocket to it from Python's standard library (tests/support), and
# stops it.
foreach(name serving limits access stream)
  add_test(NAME http_${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(http_${name} PROPERTIES ENVIRONMENT "${server_test_env}" TIMEOUT 300)
endforeach()

# CachedBody, the cache of GET /api/figures, on its own.
bopbop_test(test_cached_body test_cached_body.cpp)
target_link_libraries(test_cached_body PRIVATE bopbop_http)
