# The paper's section 4 (docs/results.md): its trends on BopBop's sweeps.
bopbop_test(test_figures test_figures.cpp)
target_link_libraries(test_figures PRIVATE bopbop_study)
