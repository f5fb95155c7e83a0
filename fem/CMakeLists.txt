# fem: the deal.II continuum model of the far field.
add_library(fdem_fem
  orthotropic_elasticity.cc
  elasticity_solver.cc
  distributed_mesh.cc
  plate_mesh.cc
  stress_concentration.cc
)
target_include_directories(fdem_fem PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include/fdem>)
find_package(OpenMP REQUIRED)
target_link_libraries(fdem_fem PUBLIC fdem_common PRIVATE OpenMP::OpenMP_CXX)
# make_lap_joint_plates_mesh runs gmsh on meshes/lap_joint_plates.geo (FDEM_MESHES_DIR overrides).
target_compile_definitions(fdem_fem PRIVATE FDEM_MESHES_DIR="${PROJECT_SOURCE_DIR}/meshes")
target_compile_options(fdem_fem PRIVATE ${FDEM_WARNINGS})
fdem_use_deal_ii(fdem_fem)
