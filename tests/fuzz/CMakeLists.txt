# Fuzz targets (docs/testing.md): each file defines LLVMFuzzerTestOneInput over one parser or
# checker. With BOPBOP_FUZZ (clang) each is a libFuzzer program, fuzz_NAME, that scripts/fuzz
# runs; in the other builds a replay driver runs every kept input once, as the test fuzz_NAME.
set(fuzz_targets gait_json zmp_schedule urdf static_files)
foreach(name ${fuzz_targets})
  if(BOPBOP_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${name} fuzz_${name}.cpp replay.cpp)
    add_test(NAME fuzz_${name} COMMAND fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                                       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  target_link_libraries(fuzz_${name} PRIVATE bopbop_api bopbop_warnings)
  target_compile_definitions(fuzz_${name} PRIVATE BOPBOP_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
endforeach()
