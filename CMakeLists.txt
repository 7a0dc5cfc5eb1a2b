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
# Eigen and Beast are slow to compile on two cores: with ccache a rebuild, or CI's fresh checkout
# on a machine that built before (scripts/build sets ccache's base_dir), reuses earlier work.
find_program(BOPBOP_CCACHE ccache)
if(BOPBOP_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${BOPBOP_CCACHE})
endif()

option(BOPBOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BOPBOP_BENCHMARKS "Build the Google Benchmark programs" ON)
option(BOPBOP_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; docs/testing.md)" OFF)
option(BOPBOP_PYTHON "Build the Python package bopbop (python/: pybind11, Debian's python3)" ON)
# Debian's python3, the one its python3-numpy, python3-distributed and pybind11-dev are for (another
# python3, pyenv's say, may come first on PATH).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the package bopbop is built for")
include(CTest)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)

add_library(bopbop_warnings INTERFACE)
target_compile_options(bopbop_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(BOPBOP_SANITIZE)
  # -fno-sanitize-recover=all: an undefined behaviour ends the program, so that a test fails.
  target_compile_options(bopbop_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=all)
  target_link_options(bopbop_warnings INTERFACE -fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's instrumentation makes this warning fire inside libstdc++ (std::function in <regex>).
    target_compile_options(bopbop_warnings INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
if(BOPBOP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BOPBOP_FUZZ needs clang's libFuzzer: configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
endif()

if(BOPBOP_PYTHON)
  # The extension module links the engine and the study room into a shared object. Without
  # semantic interposition -fPIC code inlines and calls as -fPIE code does (no slower engine).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  add_compile_options(-fno-semantic-interposition)
endif()

# The front end's page, built (web/tools/build.mjs: one minified module bundled by esbuild from
# web/ and its npm packages, content-hashed names, a .gz beside each text file) into
# build/<preset>/web, which `bopbop serve` serves by default (docs/web.md). Needs Node.js and
# web/node_modules (npm ci in web/, which scripts/setup runs). Off: serve web/ as it is.
option(BOPBOP_WEB "Build the front end's bundle into the build folder and serve it by default" ON)
if(BOPBOP_WEB)
  find_program(BOPBOP_NODE node REQUIRED)
  set(BOPBOP_WEB_DEFAULT ${PROJECT_BINARY_DIR}/web)
  # The depfile the script writes names every file the bundle was made of, so a change in any
  # module (or a module added to the import graph) rebuilds it.
  add_custom_command(OUTPUT ${BOPBOP_WEB_DEFAULT}/index.html
    COMMAND ${BOPBOP_NODE} ${PROJECT_SOURCE_DIR}/web/tools/build.mjs ${BOPBOP_WEB_DEFAULT}
            --depfile ${PROJECT_BINARY_DIR}/web.d
    DEPENDS ${PROJECT_SOURCE_DIR}/web/tools/build.mjs ${PROJECT_SOURCE_DIR}/web/index.html
            ${PROJECT_SOURCE_DIR}/web/package-lock.json
    DEPFILE ${PROJECT_BINARY_DIR}/web.d
    COMMENT "Building the front end into ${BOPBOP_WEB_DEFAULT}"
    VERBATIM)
  add_custom_target(web_bundle ALL DEPENDS ${BOPBOP_WEB_DEFAULT}/index.html)
else()
  set(BOPBOP_WEB_DEFAULT ${PROJECT_SOURCE_DIR}/web)
endif()

add_subdirectory(engine)
add_subdirectory(server)
if(BOPBOP_FUZZ)
  # Coverage feedback from the code that takes outside input (the parsers and checkers the fuzz
  # targets feed, and the targets themselves: tests/fuzz), not from the numerics: instrumenting
  # every comparison of the dynamics made the sanitized tests, which share this build, 3.4 times
  # slower.
  set(fuzzed engine/gait.cpp engine/solution_io.cpp engine/urdf.cpp server/http/message.cpp
             server/http/static_files.cpp server/api/error_answers.cpp)
  set_source_files_properties(${fuzzed} DIRECTORY engine server PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
if(BOPBOP_PYTHON)
  add_subdirectory(python)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(BOPBOP_BENCHMARKS)
  add_subdirectory(bench)
endif()
