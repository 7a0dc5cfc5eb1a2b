cmake_minimum_required(VERSION 3.25)
project(bopbop VERSION 0.1.0 DESCRIPTION "Biped walking simulator (Vukobratovic semi-inverse method)" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O3, not CMake's -O2-free default: the fixed-size Eigen passes need the inlining (2.5x here).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(BOPBOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BOPBOP_BENCHMARKS "Build the Google Benchmark programs" ON)
include(CTest)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

add_library(bopbop_warnings INTERFACE)
target_compile_options(bopbop_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(BOPBOP_SANITIZE)
  # -Wno-maybe-uninitialized: GCC 12's instrumentation makes that warning fire inside
  # libstdc++ (std::function in <regex>), not in our code.
  target_compile_options(bopbop_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=all -Wno-maybe-uninitialized)
  target_link_options(bopbop_warnings INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(engine)
add_subdirectory(server)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(BOPBOP_BENCHMARKS)
  add_subdirectory(bench)
endif()
