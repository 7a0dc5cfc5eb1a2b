bopbop_test(test_cash_karp test_cash_karp.cpp malloc_counter.cpp)

bopbop_test(test_urdf test_urdf.cpp)
# models/bopbop.urdf must be exactly what scripts/make_urdf.py writes with its defaults.
add_test(NAME urdf_generator_matches_committed_file
  COMMAND /bin/sh -c "/usr/bin/python3 scripts/make_urdf.py --out \"$1\" && diff -u models/bopbop.urdf \"$1\""
          sh ${CMAKE_CURRENT_BINARY_DIR}/bopbop_generated.urdf
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
bopbop_test(test_dynamics test_dynamics.cpp)
bopbop_test(test_solver test_solver.cpp)
bopbop_test(test_leg_motion test_leg_motion.cpp)
bopbop_test(test_step_on_model test_step_on_model.cpp malloc_counter.cpp)
bopbop_test(test_online test_online.cpp malloc_counter.cpp)
bopbop_test(test_director test_director.cpp malloc_counter.cpp)
bopbop_test(test_balance test_balance.cpp)
bopbop_test(test_fall test_fall.cpp)
bopbop_test(test_gait_change test_gait_change.cpp)
