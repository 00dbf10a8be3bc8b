find_package(benchmark QUIET)
add_executable(softgrain_bench bench_main.cpp bench_efg.cpp bench_fullscale.cpp bench_pores.cpp bench_process.cpp)
target_link_libraries(softgrain_bench PRIVATE softgrain_core OpenMP::OpenMP_CXX)
target_include_directories(softgrain_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(softgrain_bench PRIVATE SOFTGRAIN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  SOFTGRAIN_BINARY="$<TARGET_FILE:softgrain>")
add_dependencies(softgrain_bench softgrain)  # the pore rows run the command
