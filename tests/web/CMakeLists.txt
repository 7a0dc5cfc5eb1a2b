# The front end in Debian's chromium against the real server (tests/web/run.sh): the unbundled
# page of web/, and the built one (BOPBOP_WEB) when there is one.
add_test(NAME web COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh $<TARGET_FILE:bopbop>)
set_tests_properties(web PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT "BOPBOP_WEB_BUILT=${BOPBOP_WEB_DEFAULT}")
