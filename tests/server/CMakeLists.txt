# The server, end to end: each test starts the real `bopbop serve` on a free loopback port
# (--port 0), talks HTTP and WebSocket to it from Python's standard library, and stops it.

# The WebSocket load client of docs/performance.md (tests/load/server_bench.sh runs it); plain
# sockets, so it builds in seconds.
add_executable(ws_load ${PROJECT_SOURCE_DIR}/tests/load/ws_load.cpp)
target_link_libraries(ws_load PRIVATE nlohmann_json::nlohmann_json bopbop_warnings)

set(server_test_env "BOPBOP=$<TARGET_FILE:bopbop>;WS_LOAD=$<TARGET_FILE:ws_load>;BOPBOP_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
foreach(name rest stream serving limits access examples load figures preset_durability)
  add_test(NAME server_${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(server_${name} PROPERTIES ENVIRONMENT "${server_test_env}" TIMEOUT 300)
endforeach()

# The soak test of docs/reliability.md, short: a minute of mixed and bad traffic on 100 WebSocket
# clients (tests/load/soak.py --duration 600 is the long run).
add_test(NAME soak COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/load/soak.py --duration 60)
set_tests_properties(soak PROPERTIES ENVIRONMENT "${server_test_env}" TIMEOUT 300 LABELS soak)

# CachedBody, the cache of GET /api/figures, on its own.
bopbop_test(test_cached_body test_cached_body.cpp)
target_link_libraries(test_cached_body PRIVATE bopbop_app)
