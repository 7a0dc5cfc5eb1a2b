# The REST API against the real server (tests/support/bopbop_server.py): every endpoint, the live
# walk in sequence (change, push, fall, start again), grid sweeps and searches, the paper's
# figures over REST, presets that survive SIGKILL, and the examples as a user runs them.
foreach(name rest walk frame_rate preview studies figures preset_durability examples controller body)
  add_test(NAME api_${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py)
  set_tests_properties(api_${name} PROPERTIES ENVIRONMENT "${server_test_env}" TIMEOUT 300)
endforeach()

# The Foxglove endpoint through Foxglove's own client library (@foxglove/ws-protocol, pinned in
# tests/api/foxglove's lockfile), compared with /ws's frames (docs/foxglove.md).
add_test(NAME api_foxglove COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/run.sh $<TARGET_FILE:bopbop>)
set_tests_properties(api_foxglove PROPERTIES TIMEOUT 300)

# Recordings (bopbop walk --record, /api/recorder, /api/recordings) read back by Foxglove's own
# MCAP reader (@mcap/core, pinned in tests/api/mcap's lockfile), and their durability under SIGKILL.
add_test(NAME api_mcap COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap/run.sh $<TARGET_FILE:bopbop>)
set_tests_properties(api_mcap PROPERTIES TIMEOUT 300)

# The numbers of the display-rate messages (json_appender.hpp) against printf's %g.
bopbop_test(test_json_appender test_json_appender.cpp)
target_link_libraries(test_json_appender PRIVATE bopbop_api)
