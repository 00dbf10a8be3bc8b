add_library(softgrain_geometry
  polygon.cpp
  contour.cpp
  descriptors.cpp
  shape_generator.cpp
  shape_io.cpp
  shape_import.cpp
  packing_geometry.cpp
  raster.cpp
  chambers.cpp
  pores.cpp
  psd.cpp
  pore_roi.cpp
  pore_report.cpp
  pore_scene.cpp
  pore_network.cpp
  permeability.cpp
)
target_include_directories(softgrain_geometry PUBLIC ${PROJECT_SOURCE_DIR})
# OpenCV (pore pixelization): core and imgproc here; imgcodecs for the apps' PNGs.
# CHOLMOD: the pressure solve of the pore network (permeability.cpp).
softgrain_pch(softgrain_geometry <Eigen/Core> <vector> <string>)
target_link_libraries(softgrain_geometry
  PUBLIC Eigen3::Eigen CGAL::CGAL tomlplusplus::tomlplusplus opencv_core opencv_imgproc SuiteSparse::CHOLMOD
  PRIVATE softgrain_warnings)
