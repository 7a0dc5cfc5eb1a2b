# The WebSocket load client of docs/performance.md (server_bench.sh runs it); plain sockets, so it
# builds in seconds.
add_executable(ws_load ws_load.cpp)
target_link_libraries(ws_load PRIVATE nlohmann_json::nlohmann_json bopbop_warnings)

# Pacing under load: frames keep their rate with many clients and requests.
add_test(NAME load COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_load.py)
set_tests_properties(load PROPERTIES ENVIRONMENT "${server_test_env}" TIMEOUT 300)

# The soak test of docs/reliability.md, short: a minute of mixed and bad traffic on 100 WebSocket
# clients (soak.py --duration 600 is the long run).
add_test(NAME soak COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/soak.py --duration 60)
set_tests_properties(soak PROPERTIES ENVIRONMENT "${server_test_env}" TIMEOUT 300 LABELS soak)
