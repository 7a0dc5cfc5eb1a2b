# The command line, end to end: outputs, --help, the documented exit statuses.
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:bopbop>)
# `bopbop figures`: the files, the images, the claims, exit 1 when gnuplot cannot run.
add_test(NAME figures_command COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_figures_command.sh $<TARGET_FILE:bopbop>)

# `bopbop walk` as a user runs it: the binary, its CSV and JSON Lines parsed back.
bopbop_test(test_walk test_walk.cpp)
add_dependencies(test_walk bopbop)
target_compile_definitions(test_walk PRIVATE BOPBOP_EXE="$<TARGET_FILE:bopbop>")
add_test(NAME walk_csv COMMAND bopbop walk --steps 3 --format csv --out ${CMAKE_CURRENT_BINARY_DIR}/walk.csv)
