# The paper's section 4 (docs/results.md): its trends on BopBop's sweeps.
bopbop_test(test_figures test_figures.cpp)
target_link_libraries(test_figures PRIVATE bopbop_study)
# Grids, the sweep's warm-start chains, their JSON and CSV; the search for the cheapest gait.
foreach(name test_gait_grid test_gait_optimizer)
  bopbop_test(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE bopbop_study)
endforeach()
