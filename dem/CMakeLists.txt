# dem: the bonded-particle engine. Eigen and the standard library only: no deal.II header may be
# included from here (checked by the test `dem_has_no_deal_ii_headers`).
add_library(fdem_dem
  lattice.cc
  contact_stiffness.cc
  parallel_bond.cc
  plate_lattice.cc
  stable_time_step.cc
  spectral_time_step.cc
  bonded_particle_simulation.cc
  virtual_material_test.cc
  tension_test.cc
  plate_tension_test.cc
  bolt_assembly.cc
  lap_joint_lattice.cc
  lap_joint_model.cc
  spring_bolt_estimate.cc
  bolt_failure.cc
)
target_include_directories(fdem_dem PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include/fdem>)
find_package(OpenMP REQUIRED)
target_link_libraries(fdem_dem PUBLIC fdem_common Threads::Threads OpenMP::OpenMP_CXX)
# The force loops never read errno: let sqrt compile to the instruction.
target_compile_options(fdem_dem PRIVATE ${FDEM_WARNINGS} -fno-math-errno)
# The bond loop without contractions into fused multiply-adds: the compiler contracts the
# vector path's lanes (dem/parallel_bond_block.h) and the scalar bond update differently, and
# local damping, which switches with a velocity's sign, turns their last-bit differences into
# different runs. Without, the two paths give the same results to the last bit, and so do
# machines with and without FMA.
set_source_files_properties(bonded_particle_simulation.cc PROPERTIES COMPILE_OPTIONS
                            -ffp-contract=off)
