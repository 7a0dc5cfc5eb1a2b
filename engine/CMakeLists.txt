# The engine: the maths and the files it is handed. No network, no threads of its own.
add_library(bopbop_engine STATIC
  model.cpp
  leg_motion.cpp
  urdf.cpp
  kinematics.cpp
  dynamics.cpp
  newton_euler.cpp
  gait.cpp
  zmp.cpp
  semi_inverse.cpp
  periodic_gait.cpp
  solver.cpp
  solution_io.cpp
  forward_dynamics.cpp
  online.cpp
  world.cpp
  director.cpp
)
target_include_directories(bopbop_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bopbop_engine
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE urdfdom::urdfdom_model bopbop_warnings)
