add_library(softgrain_geometry
  polygon.cpp
  contour.cpp
  descriptors.cpp
  shape_generator.cpp
  shape_io.cpp
  packing_geometry.cpp
)
target_include_directories(softgrain_geometry PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(softgrain_geometry
  PUBLIC Eigen3::Eigen CGAL::CGAL tomlplusplus::tomlplusplus
  PRIVATE softgrain_warnings)
