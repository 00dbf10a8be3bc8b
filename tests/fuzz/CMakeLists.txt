# libFuzzer targets (issue 9): clang only, off by default; tests/fuzz/run.sh
# builds them in build/fuzz and runs each for a while. Not part of ctest.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SOFTGRAIN_BUILD_FUZZ needs clang (libFuzzer): CXX=clang++ cmake --preset fuzz")
endif()
foreach(target config snapshot checkpoint dataset)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE softgrain_core)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
