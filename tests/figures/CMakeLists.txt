# The paper's section 4 (docs/results.md): its trends on BopBop's sweeps, and `bopbop figures`
# end to end.
bopbop_test(test_figures test_figures.cpp)
target_link_libraries(test_figures PRIVATE bopbop_app)
add_test(NAME figures_command COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_figures_command.sh $<TARGET_FILE:bopbop>)
