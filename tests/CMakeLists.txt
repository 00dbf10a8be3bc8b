include(GoogleTest)
file(GLOB SOFTGRAIN_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
file(GLOB SOFTGRAIN_VALIDATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*.cpp)
file(GLOB SOFTGRAIN_REGRESSION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/*.cpp)

function(softgrain_test_exe name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE softgrain_core GTest::gtest_main OpenMP::OpenMP_CXX)
  softgrain_pch(${name} <gtest/gtest.h> <Eigen/Core> <toml++/toml.h>)
  target_compile_definitions(${name} PRIVATE SOFTGRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SOFTGRAIN_BINARY="$<TARGET_FILE:softgrain>")
  # One OpenMP thread per test process: ctest runs tests side by side, and
  # oversubscribed OpenMP barriers spin (a 2-thread run under load was 5x slower).
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1500 ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()

softgrain_test_exe(unit_tests ${SOFTGRAIN_UNIT_TESTS})
softgrain_test_exe(validation_tests ${SOFTGRAIN_VALIDATION_TESTS})
if(SOFTGRAIN_REGRESSION_TESTS)
  softgrain_test_exe(regression_tests ${SOFTGRAIN_REGRESSION_TESTS})
  add_dependencies(regression_tests softgrain)
  target_include_directories(regression_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
target_include_directories(validation_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(validation_tests softgrain)  # the diagnosis tests run the command
target_include_directories(unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

if(SOFTGRAIN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
