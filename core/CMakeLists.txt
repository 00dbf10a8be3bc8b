add_library(softgrain_core
  world.cpp world_soft.cpp world_rolling.cpp
  config.cpp sweep_config.cpp sweep.cpp sweep_tables.cpp process_pool.cpp
  deposition.cpp grains_config.cpp oedometer.cpp oedometer_config.cpp oedometer_curves.cpp csv_table.cpp servo.cpp servo_accuracy.cpp biaxial.cpp
  dataset.cpp series_simulation.cpp
  measurements.cpp
  contact_network.cpp micromechanics.cpp
  packing_permeability.cpp
  snapshot.cpp vtk_output.cpp config_reference.cpp
  h5io.cpp checkpoint.cpp
  blowup.cpp signals.cpp
  run_output.cpp
  state_hash.cpp step_stability.cpp
)
softgrain_pch(softgrain_core <Eigen/Core> <toml++/toml.h> <vector> <string>)
target_include_directories(softgrain_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(softgrain_core
  PUBLIC softgrain_contact softgrain_meshfree softgrain_geometry
         tomlplusplus::tomlplusplus hdf5::hdf5
  PRIVATE softgrain_warnings OpenMP::OpenMP_CXX)
target_compile_definitions(softgrain_core PUBLIC SOFTGRAIN_VERSION="${PROJECT_VERSION}")
target_compile_definitions(softgrain_core PRIVATE SOFTGRAIN_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
