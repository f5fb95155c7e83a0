# coupling: the bridging-domain handshake between fem/ and dem/.
add_library(fdem_coupling
  bridging_domain.cc
  handshake.cc
  hybrid_lap_joint.cc
  hybrid_plate.cc
  hybrid_model.cc
  hybrid_tension.cc
  lattice_continuum.cc
  multiplier_solver.cc
  particle_patches.cc
)
target_include_directories(fdem_coupling PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include/fdem>)
target_link_libraries(fdem_coupling PUBLIC fdem_fem fdem_dem)
target_compile_options(fdem_coupling PRIVATE ${FDEM_WARNINGS})
fdem_use_deal_ii(fdem_coupling)
