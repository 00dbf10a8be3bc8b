# Element-Free Galerkin soft grains (issue 3). Nothing is built here yet: the
# rigid core (World, contact) is in place first; see meshfree/README.md.
add_library(softgrain_meshfree INTERFACE)
target_include_directories(softgrain_meshfree INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(softgrain_meshfree INTERFACE softgrain_geometry SuiteSparse::CHOLMOD)
