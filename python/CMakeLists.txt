# The Python package bopbop: the extension module bopbop._bopbop (pybind11, python/src) on the
# engine and the study room, and the pure-Python parts (python/bopbop), laid out as one package
# in ${CMAKE_BINARY_DIR}/python/bopbop with a copy of the reference robot's two model files, so
# that `PYTHONPATH=build/release/python /usr/bin/python3 -c "import bopbop"` works from the build
# and `cmake --install` puts the same folder into Debian's python3 (README, "From Python").
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(BOPBOP_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/bopbop CACHE INTERNAL "the built Python package")
pybind11_add_module(_bopbop NO_EXTRAS  # no LTO: the engine it links is not built for it
  src/module.cpp src/gait_bindings.cpp src/solve_bindings.cpp src/sweep_bindings.cpp src/walk_bindings.cpp
  src/optimize_bindings.cpp)
target_include_directories(_bopbop PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_bopbop PRIVATE bopbop_study bopbop_warnings)
set_target_properties(_bopbop PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${BOPBOP_PACKAGE_DIR})

# The pure-Python modules and the model files, copied at configure time (CMake configures again
# when one changes).
file(GLOB package_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/bopbop CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/bopbop/*.py)
foreach(file ${package_sources})
  configure_file(bopbop/${file} ${BOPBOP_PACKAGE_DIR}/${file} COPYONLY)
endforeach()
foreach(file bopbop.urdf anthropometry/anthropometry.csv anthropometry/anthropometry_SOURCE.txt
             human_gait/derived_right_leg_cycle_101pts.csv human_gait/SOURCE.txt)
  configure_file(${PROJECT_SOURCE_DIR}/models/${file} ${BOPBOP_PACKAGE_DIR}/models/${file} COPYONLY)
endforeach()

set(BOPBOP_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "where `cmake --install` puts the package bopbop, under CMAKE_INSTALL_PREFIX")
install(DIRECTORY ${BOPBOP_PACKAGE_DIR} DESTINATION ${BOPBOP_PYTHON_INSTALL_DIR} COMPONENT python
        PATTERN "__pycache__" EXCLUDE)
