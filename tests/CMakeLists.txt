find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per label; every test in it carries the label, so `ctest -L unit` etc. select.
function(fdem_test_executable name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${FDEM_WARNINGS})
  target_compile_definitions(${name} PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

fdem_test_executable(fdem_unit_tests unit
  unit/test_elastic_constants.cc
  unit/test_lattice.cc
  unit/test_lap_joint_lattice.cc
  unit/test_results_writer.cc
  unit/test_bridging_domain.cc
  unit/test_hybrid_lap_joint.cc
  unit/test_bolt_pattern.cc
  unit/test_bolt_failure.cc
  unit/test_particle_patches.cc
)
target_link_libraries(fdem_unit_tests PRIVATE fdem_dem fdem_coupling fdem_common)
fdem_use_deal_ii(fdem_unit_tests)

fdem_test_executable(fdem_input_tests unit
  unit/test_parameter_files.cc
  unit/test_elasticity_tensor.cc
)
target_link_libraries(fdem_input_tests PRIVATE fdem_input fdem_fem)
fdem_use_deal_ii(fdem_input_tests)

fdem_test_executable(fdem_verification_tests verification
  verification/test_contact_stiffness_equations.cc
  verification/test_parallel_bond.cc
  verification/test_bolt_contact.cc
  verification/test_bolt_assembly.cc
  verification/test_lap_joint.cc
  verification/test_lattice_elastic_constants.cc
  verification/test_stability_matrix.cc
  verification/test_spectral_time_step.cc
  verification/test_quasi_static_loading.cc
  verification/test_checkpoint.cc
  verification/test_bond_law.cc
  verification/test_bond_block.cc
  verification/test_held_bonds.cc
  verification/test_bond_lengths.cc
)
target_link_libraries(fdem_verification_tests PRIVATE fdem_dem)

# The continuum model (deal.II, Trilinos: MPI initialised by its own main()).
add_executable(fdem_fem_tests fem_test_main.cc verification/test_fem_elasticity.cc
               verification/test_fem_plate.cc verification/test_fem_stability.cc)
target_link_libraries(fdem_fem_tests PRIVATE fdem_fem GTest::gtest)
target_compile_options(fdem_fem_tests PRIVATE ${FDEM_WARNINGS})
target_compile_definitions(fdem_fem_tests PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdem_use_deal_ii(fdem_fem_tests)
gtest_discover_tests(fdem_fem_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# The handshake and the hybrid model (deal.II and the particle engine; MPI as the fem tests).
add_executable(fdem_coupling_tests fem_test_main.cc verification/test_handshake.cc
               verification/test_hybrid_patch.cc)
target_link_libraries(fdem_coupling_tests PRIVATE fdem_coupling fdem_fem fdem_dem GTest::gtest)
target_compile_options(fdem_coupling_tests PRIVATE ${FDEM_WARNINGS})
target_compile_definitions(fdem_coupling_tests PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdem_use_deal_ii(fdem_coupling_tests)
gtest_discover_tests(fdem_coupling_tests PROPERTIES LABELS verification DISCOVERY_TIMEOUT 60)

# The continuum on a mesh distributed over processes, against the one-process solver: run under
# mpirun on 2 processes (and on 1; --oversubscribe: on a machine with fewer cores too). OpenMPI
# refuses root without its two variables.
add_executable(fdem_mpi_tests fem_test_main.cc mpi/test_distributed_continuum.cc)
target_link_libraries(fdem_mpi_tests PRIVATE fdem_fem GTest::gtest)
target_compile_options(fdem_mpi_tests PRIVATE ${FDEM_WARNINGS})
fdem_use_deal_ii(fdem_mpi_tests)
find_program(FDEM_MPIEXEC NAMES mpiexec mpirun REQUIRED)
foreach(np 1 2)
  add_test(NAME mpi.distributed_continuum_np${np}
           COMMAND ${FDEM_MPIEXEC} --oversubscribe -np ${np} $<TARGET_FILE:fdem_mpi_tests>)
  set_tests_properties(mpi.distributed_continuum_np${np} PROPERTIES LABELS verification
                       PROCESSORS ${np}
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
endforeach()

fdem_test_executable(fdem_validation_tests validation
  validation/test_table2.cc
)
target_link_libraries(fdem_validation_tests PRIVATE fdem_dem)

# The command line, end to end: bad input exits non-zero with a message naming the entry, and
# writes nothing. Each case is one ctest entry driven by cli/expect.cmake.
find_program(FDEM_GMSH gmsh)
function(fdem_cli_test name label expect_rc regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND}
                   -DFDEM=$<TARGET_FILE:fdem> -DEXPECT_RC=${expect_rc} -DREGEX=${regex}
                   "-DGEO=${FDEM_CLI_GEO}" -DGMSH=${FDEM_GMSH}
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/cli_work/${name}
                   "-DARGS=${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS ${label})
endfunction()
# Debian's python3 (as the plots) runs the scripts' tests and the hybrid-against-DEM check.
set(FDEM_SCRIPT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python for the tests of apps/scripts")
include(cli/cli_tests.cmake)

# Particle snapshots (HDF5 + XDMF) and the result plots.
include(snapshot_tests.cmake OPTIONAL)

# The study scripts' own logic (apps/scripts): the interlaminar fit's rule on made-up sweeps whose
# answer is known by construction, and its errors on bad input; the strength calibration's search
# on made-up curves; the sweep's table and its --resume with a stand-in fdem. Debian's python3 (as
# the plots).
add_test(NAME scripts.fit_interlaminar
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_fit_interlaminar.py)
set_tests_properties(scripts.fit_interlaminar PROPERTIES LABELS unit)
add_test(NAME scripts.calibrate_strengths
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_calibrate_strengths.py)
set_tests_properties(scripts.calibrate_strengths PROPERTIES LABELS unit)
add_test(NAME scripts.sweep
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_sweep.py)
set_tests_properties(scripts.sweep PROPERTIES LABELS unit)
add_test(NAME scripts.engine_speed
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_engine_speed.py)
set_tests_properties(scripts.engine_speed PROPERTIES LABELS unit)
# docs/parameters.md is generated from `fdem template scene` (apps/scripts/parameter_docs.py), so
# that the parameter reference cannot drift from the declarations: this fails, naming the first
# line that differs, until the page is regenerated.
add_test(NAME Docs.ParametersAgreeWithTheTemplate
         COMMAND ${FDEM_SCRIPT_PYTHON} ${PROJECT_SOURCE_DIR}/apps/scripts/parameter_docs.py --check
                 --fdem $<TARGET_FILE:fdem> --output ${PROJECT_SOURCE_DIR}/docs/parameters.md)
set_tests_properties(Docs.ParametersAgreeWithTheTemplate PROPERTIES LABELS unit)

# Engine dynamics: wave speed, energy conservation.
include(engine_tests.cmake OPTIONAL)

# Layering: no deal.II header anywhere in dem/ (docs/developer_guide.md, Layering: dem uses Eigen
# and the standard library only) and no include of fem/ from dem/ or of dem/ from fem/.
add_test(NAME layering.dem_has_no_deal_ii_headers
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_layering.cmake)
set_tests_properties(layering.dem_has_no_deal_ii_headers PROPERTIES LABELS unit)
