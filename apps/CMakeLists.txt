add_executable(softgrain main.cpp cmd_deposit.cpp cmd_shapes.cpp cmd_oedometer.cpp
                         cmd_pores.cpp pore_figures.cpp plot.cpp)
target_sources(softgrain PRIVATE cmd_analyze.cpp micro_figures.cpp)
target_link_libraries(softgrain PRIVATE softgrain_core CLI11::CLI11 softgrain_warnings opencv_imgcodecs)
