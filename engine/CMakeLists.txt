# The engine: the maths and the files it is handed. No network, no threads of its own.
add_library(bopbop_engine STATIC
  errors.cpp
  model.cpp
  model_mismatch.cpp
  leg_motion.cpp
  urdf.cpp
  body.cpp
  kinematics.cpp
  dynamics.cpp
  newton_euler.cpp
  gait.cpp
  zmp.cpp
  semi_inverse.cpp
  periodic_gait.cpp
  offline_stage.cpp
  solution_io.cpp
  forward_dynamics.cpp
  nominal.cpp
  balance.cpp
  modules.cpp
  fall.cpp
  motion_coordinator.cpp
  sensors.cpp
  controller_port.cpp
  world.cpp
  director.cpp
  gait_change.cpp
)
target_include_directories(bopbop_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bopbop_engine
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE urdfdom::urdfdom_model bopbop_warnings)
