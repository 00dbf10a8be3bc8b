# Element-Free Galerkin soft grains (issue 3): node clouds, integration cells
# and MLS shape functions so far; see meshfree/README.md.
add_library(softgrain_meshfree node_cloud.cpp integration_cells.cpp mls.cpp neo_hookean.cpp efg_forces.cpp soft_body.cpp soft_kernel.cpp maxwell.cpp
            static_solver.cpp soft_fields.cpp)
target_include_directories(softgrain_meshfree PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(softgrain_meshfree PUBLIC softgrain_geometry SuiteSparse::CHOLMOD PRIVATE softgrain_warnings)
# The kernel's lanes must give the bits of a single body in every build of it
# (soft_kernel.hpp): no fused multiply-adds.
set_source_files_properties(soft_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
