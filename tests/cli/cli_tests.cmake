# fdem_cli_test(name label expected-exit-status output-regex args...)
set(MAT ${PROJECT_SOURCE_DIR}/apps/scenes/materials/extren500.prm)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

fdem_cli_test(help unit 0 "calibrate FILE.prm" --help)
fdem_cli_test(calibrate_help unit 0 "--lattice" calibrate --help)
fdem_cli_test(template_scene unit 0 "subsection Material.*set E1" template scene)
fdem_cli_test(unknown_command unit 2 "unknown command 'frobnicate'" frobnicate)
fdem_cli_test(unknown_option unit 2 "unknown option '--radious'" calibrate ${MAT} --radious 1e-3)

# Table 2 through the command line (the paper's R = 0.5093 mm), and --output writing summary.json.
fdem_cli_test(calibrate_table2 validation 0 "normal  k_n +18\\.31[0-9]e6 +2\\.94[0-9]e6 +6\\.900e6 +3\\.159e6"
              calibrate ${MAT} --radius 0.5093e-3 --output out)
fdem_cli_test(calibrate_json unit 0 "\"normal_stiffness_Pa_per_m\": {[^}]*\"xx\""
              calibrate ${MAT} --json)
# The nine constants the lattice delivers beside the material's; --measure adds the virtual test's.
fdem_cli_test(calibrate_lattice_constants unit 0 "G13 +2\\.930 / +1\\.917 GPa +-34\\.6 %"
              calibrate ${MAT})
fdem_cli_test(calibrate_measure verification 0 "G13 +2\\.930 / +1\\.917 / +1\\.93[0-9] GPa"
              calibrate ${MAT} --measure)
fdem_cli_test(calibrate_full unit 0 "'full' lattice.*xz.*relative residual: [0-9.e+-]*"
              calibrate ${MAT} --lattice full)
fdem_cli_test(calibrate_scene unit 0 "R = 0\\.32 mm \\(scene: thickness 6\\.4 mm / \\(2 x 10 layers\\)\\)"
              calibrate ${DATA}/scene_minimal.prm)

# Bad input: exit 2, the message names the entry and the value, nothing written.
fdem_cli_test(bad_unknown_entry unit 2 "No entry with name <Youngs modulus>"
              calibrate ${DATA}/unknown_entry.prm --output out)
fdem_cli_test(bad_poisson_range unit 2 "1\\.5.*nu12|nu12.*1\\.5"
              calibrate ${MAT} --set Material/nu12=1.5 --output out)
fdem_cli_test(bad_negative_modulus unit 2 "-5e9.*E2|E2.*-5e9"
              calibrate ${MAT} --set Material/E2=-5e9 --output out)
fdem_cli_test(bad_zero_modulus unit 2 "E3 = 0 Pa is not admissible"
              calibrate ${MAT} --set Material/E3=0 --output out)
fdem_cli_test(bad_missing_file unit 2 "no_such_material\\.prm' does not exist"
              calibrate ${DATA}/no_such_material.prm --output out)
fdem_cli_test(bad_inadmissible unit 2 "not admissible.*= -0\\.512 must be positive"
              calibrate ${DATA}/inadmissible.prm --output out)
fdem_cli_test(bad_unrepresentable unit 2 "cannot represent this material: ks_xx = ks_yy = ks_xy = 2 delta/3 \\(c66 - c12\\)"
              calibrate ${MAT} --set Material/G12=1.5e9 --output out)
fdem_cli_test(bad_unrepresentable_full unit 2 "'full' lattice cannot represent.*0\\.4 delta \\(c66 - c12\\)"
              calibrate ${MAT} --lattice full --set Material/G12=1.5e9 --output out)
fdem_cli_test(bad_set_unknown unit 2 "--set 'Material/E4=1e9'.*E4"
              calibrate ${MAT} --set Material/E4=1e9 --output out)
fdem_cli_test(bad_radius unit 2 "--radius = '-x' is not a number"
              calibrate ${MAT} --radius -x --output out)
fdem_cli_test(bad_lattice unit 2 "--lattice = 'hex' is not known: use one of paper.full"
              calibrate ${MAT} --lattice hex --output out)

# --- the paper's plates, coarse (3 layers through the thickness), in CI --------------------------
# Bounds from physics, not from earlier runs:
#  - stiffness: the gauge modulus (load / gauge displacement x gauge length / area) is E1 or E2
#    within 3 % (the lattice reproduces them within 0.2 % in the virtual tests; the rest is the
#    finite section's edge columns and the gauge's discreteness);
#  - strength (the equilibrium reading, as the docs report it): no higher than the affine
#    estimate at which the first bond of the controlling class breaks (xx: sigma_x = 330 MPa E1 /
#    (kn_xx 2R) = 308.8 MPa; yy: 55 MPa E2 / (kn_yy 2R) = 101.4 MPa; +1 % for the discrete load
#    steps), and no lower than 85 % of it (the grips' and the edges' stress concentrations are
#    milder than that);
#  - the holed plate breaks across the hole (net section): nine in ten broken bonds lie within the
#    hole's radius plus two ball diameters (5 + 4.3 mm) of its centre line (the crack runs along
#    the lattice, a row or two off the hole's axis; the grips are 50 mm away), the first is an xy
#    bond (the paper's Section 3.4), and the capacity (the equilibrium reading) lies between the
#    net section at the plain strength (15 mm x 6.4 mm x 308.8 MPa = 29.6 kN) and that divided
#    by Lekhnitskii's orthotropic concentration factor (3.98).
function(fdem_plate_test name scene)
  cmake_parse_arguments(T "" "" "CHECKS;SETS" ${ARGN})
  add_test(NAME validation.${name}
           COMMAND ${CMAKE_COMMAND} -DFDEM=$<TARGET_FILE:fdem>
                   -DSCENE=${PROJECT_SOURCE_DIR}/apps/scenes/${scene}.prm
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/validation_work/${name}
                   "-DARGS=${T_SETS}" ${T_CHECKS}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake)
  # fdem runs two OpenMP threads (Solver/threads), so these runs take the machine to themselves
  # (RUN_SERIAL, whatever ctest -j says). Two 2-thread runs on two cores spin in each other's
  # barriers and slow down ten-fold or more: a CI run timed out at 600 s on the holed plate and
  # the joint, which take 7 s and 35 s alone.
  set_tests_properties(validation.${name} PROPERTIES LABELS validation TIMEOUT 600 PROCESSORS 2
                       RUN_SERIAL TRUE)
endfunction()
# 3 ball layers: a coarser lattice than the material's (5), so its strengths are taken as a study
# (the material file ties them to its ball radius; the run is refused otherwise).
set(AT_3_LAYERS --set "Lattice/layers through thickness=3" --set "Bond strength/calibrated ball radius=0")
# The paper's Table 3 strengths and brittle bonds (the bounds above are for bonds that break at
# their strength), pinned here so that the bounds hold whatever the material file ships.
set(COARSE ${AT_3_LAYERS} --set Output/snapshots=2 --set Output/plots=false
    --set "Bond strength/xx/normal strength=330e6" --set "Bond strength/yy/normal strength=55e6"
    --set "Bond strength/xy/normal strength=50e6" --set "Bond strength/xx/fracture energy=0")
fdem_plate_test(plate_longitudinal_coarse plate_longitudinal
  SETS ${COARSE} --set "Solver/moment contribution factor=0"
  CHECKS -DGAUGE_MODULUS_MIN=16.94e9 -DGAUGE_MODULUS_MAX=17.98e9
         -DEQUILIBRIUM_PEAK_STRESS_MIN=262.5e6 -DEQUILIBRIUM_PEAK_STRESS_MAX=311.9e6 -DFIRST_BREAK_CLASS=xx)
fdem_plate_test(plate_transverse_coarse plate_transverse
  SETS ${COARSE} --set "Solver/moment contribution factor=0"
  CHECKS -DGAUGE_MODULUS_MIN=5.354e9 -DGAUGE_MODULUS_MAX=5.686e9
         -DEQUILIBRIUM_PEAK_STRESS_MIN=86.2e6 -DEQUILIBRIUM_PEAK_STRESS_MAX=102.4e6)
fdem_plate_test(plate_hole_coarse plate_hole
  SETS ${COARSE}
  CHECKS -DEQUILIBRIUM_PEAK_LOAD_MIN=7.44e3 -DEQUILIBRIUM_PEAK_LOAD_MAX=29.6e3 -DFIRST_BREAK_CLASS=xy
         -DBAND_LO=0.0907 -DBAND_HI=0.1093 -DBAND_PERMILLE=900)

# The holed plate with the one material, as shipped (softening xx bonds), at 3 layers: its
# capacity between the same two limits with the material's xx strength (the net section at the
# plain strength, 15 mm x 6.4 mm x 308.8 MPa x 315.5 / 330 = 28.3 kN: a softening bond carries no
# more than its strength; and that over Lekhnitskii's 3.98), and the first bond to break an xy bond.
fdem_plate_test(plate_hole_material_coarse plate_hole
  SETS ${AT_3_LAYERS} --set Output/snapshots=0 --set Output/plots=false
  CHECKS -DEQUILIBRIUM_PEAK_LOAD_MIN=7.11e3 -DEQUILIBRIUM_PEAK_LOAD_MAX=28.3e3 -DFIRST_BREAK_CLASS=xy)

# The 25 mm joint at 3 layers with the one material, as shipped (its prediction): its capacity
# (the equilibrium reading, as the docs report it) lies within 25 % of the test's 16.8 kN (a
# coarse lattice: the material is calibrated at 5 layers), it breaks in the lap, around the bolt
# (95 % of the broken bonds between the lap's ends), with little interlaminar failure (at most
# 15 % of the broken bonds: the paper's 25 mm joint shows "no visible delamination"). The
# tests' clean cleavage split is not asserted: the material predicts shear-out bands with a
# partial split (docs/validation/five_targets.md).
fdem_plate_test(joint_e25_coarse joint_e25
  SETS ${AT_3_LAYERS} --set Output/snapshots=0 --set Output/plots=false
  CHECKS -DEQUILIBRIUM_PEAK_LOAD_MIN=12.6e3 -DEQUILIBRIUM_PEAK_LOAD_MAX=21.0e3
         -DBAND_LO=0.086 -DBAND_HI=0.136 -DBAND_PERMILLE=950 -DINTERLAMINAR_PERMILLE_MAX=150)

# fdem run refuses before any work, and writes nothing.
set(JOINT ${PROJECT_SOURCE_DIR}/apps/scenes/joint_e25.prm)
fdem_cli_test(run_joint_washer_inside_hole unit 2 "Joint/washer diameter = 0.008 m must exceed Geometry/hole diameter"
              run ${JOINT} --set "Joint/washer diameter=0.008" --output out)
fdem_cli_test(run_joint_without_hole unit 2 "lap joint needs the bolt hole: Geometry/hole diameter = 0"
              run ${JOINT} --set "Geometry/hole diameter=0" --output out)
fdem_cli_test(run_joint_short_gauge unit 2 "Loading/gauge length = 0.04 m: the joint's gauge spans the lap"
              run ${JOINT} --set "Loading/gauge length=0.04" --set "Lattice/layers through thickness=2"
                  --set "Bond strength/calibrated ball radius=0" --output out)
# the material's strengths belong to its 5-layer lattice: another resolution is refused, by name
fdem_cli_test(run_other_resolution unit 2
              "Bond strength/calibrated ball radius = 0.00064 m: the strengths belong to that lattice, but this scene's balls have R = Geometry/thickness / \\(2 Lattice/layers through thickness\\) = 0.0064 / \\(2 x 3\\)"
              run ${JOINT} --set "Lattice/layers through thickness=3" --output out)
fdem_cli_test(run_joint_fem unit 2 "Scene/specimen = lap joint runs in Scene/model = dem or hybrid"
              run ${JOINT} --set "Scene/model=fem" --output out)

set(HOLE ${PROJECT_SOURCE_DIR}/apps/scenes/plate_hole.prm)
fdem_cli_test(run_help unit 0 "fdem run SCENE.prm" run --help)
fdem_cli_test(run_unstable_step unit 2 "Solver/time step = 1e-06 s is above the stable step [0-9.e-]+ s.*refused"
              run ${HOLE} --set "Solver/time step=1e-6" --output out)
# Below the Gershgorin bound (2.206e-7 s) but above the limit under the local damping 0.7
# (2.183e-7 s): refused too.
fdem_cli_test(run_step_above_the_damped_limit unit 2
              "Solver/time step = 2.195e-07 s is above [0-9.e-]+ s, the stable step under Solver/local damping = 0.7.*refused"
              run ${HOLE} --set "Solver/time step=2.195e-7" --output out)

# A pulse through the handshake (wave_hybrid: 4 elements each side of its peak, elements of 4 ball
# spacings, full multipliers): the issue's target, under 1 % of its energy reflected at the overlap
# from the elements into the particles; what it leaves behind at the second overlap, on its way out
# of the particles, carries the lattice's own dispersion too (under 1 % as well); the undamped
# coupled leapfrog conserves its invariant.
add_test(NAME verification.wave_hybrid
         COMMAND ${CMAKE_COMMAND} -DFDEM=$<TARGET_FILE:fdem>
                 -DSCENE=${PROJECT_SOURCE_DIR}/apps/scenes/wave_hybrid.prm
                 -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR}/validation_work/wave_hybrid
                 -DREFLECTED_MAX=0.01 -DSECOND_MAX=0.01 -DDRIFT_MAX=1e-6
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_wave.cmake)
set_tests_properties(verification.wave_hybrid PROPERTIES LABELS verification TIMEOUT 300
                     PROCESSORS 2 RUN_SERIAL TRUE)

# The hybrid holed plate against its pure-DEM twin at 3 layers, the same strengths and loading:
# the issue's bounds (initial stiffness within 1 %, peak within 2 %, the first break the DEM's xy
# bond within a ball spacing). The 5-layer comparison of all three plates is a study
# (apps/scripts/hybrid_studies.py plates).
# The continuum scene on two processes (mpirun) against one: the same readings to the static
# solve's tolerance, one summary, one HDF5 file; a particle scene under mpirun refused.
add_test(NAME cli.fem_on_two_processes_agrees_with_one
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_mpi_fem.py
                 $<TARGET_FILE:fdem> ${FDEM_MPIEXEC}
                 ${PROJECT_SOURCE_DIR}/apps/scenes/plate_longitudinal_fem.prm
                 ${PROJECT_SOURCE_DIR}/apps/scenes/plate_hole.prm
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work/fem_on_two_processes)
set_tests_properties(cli.fem_on_two_processes_agrees_with_one PROPERTIES LABELS verification
                     PROCESSORS 2 TIMEOUT 300)

add_test(NAME validation.hybrid_hole_against_dem
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_hybrid_vs_dem.py
                 $<TARGET_FILE:fdem> ${PROJECT_SOURCE_DIR}/apps/scenes/plate_hole.prm
                 ${PROJECT_SOURCE_DIR}/apps/scenes/plate_hole_hybrid.prm
                 ${CMAKE_CURRENT_BINARY_DIR}/validation_work/hybrid_hole_against_dem
                 --stiffness 0.01 --peak 0.02 --set "Lattice/layers through thickness=3"
                 --set "Bond strength/calibrated ball radius=0")
set_tests_properties(validation.hybrid_hole_against_dem PROPERTIES LABELS validation TIMEOUT 600
                     PROCESSORS 2 RUN_SERIAL TRUE)

# The hybrid 25 mm joint against its pure-DEM twin at 3 layers, the one material and the same
# loading. Bounds: the capacity (equilibrium reading) within 2 % and the first break of the DEM's
# class within a ball spacing of it or its images (the issue's targets for the hybrid joints);
# the failure mode, each plate's cleavage split and the interlaminar share, within 0.15 (one or
# two of the 9 ball columns the split is counted over, the round-off's choice of which
# neighbouring bond breaks first once the split runs); the initial stiffness within 5 % (at
# 3 layers two linear elements through the thickness carry the plates' bending outside the lap;
# docs/validation/hybrid_joints.md has the 5-layer numbers).
add_test(NAME validation.hybrid_joint_against_dem
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_hybrid_vs_dem.py
                 $<TARGET_FILE:fdem> ${PROJECT_SOURCE_DIR}/apps/scenes/joint_e25.prm
                 ${PROJECT_SOURCE_DIR}/apps/scenes/joint_e25_hybrid.prm
                 ${CMAKE_CURRENT_BINARY_DIR}/validation_work/hybrid_joint_against_dem
                 --stiffness 0.05 --peak 0.02 --mode 0.15
                 --set "Lattice/layers through thickness=3"
                 --set "Bond strength/calibrated ball radius=0")
set_tests_properties(validation.hybrid_joint_against_dem PROPERTIES LABELS validation TIMEOUT 900
                     PROCESSORS 2 RUN_SERIAL TRUE)

# Three bolts in a row, hybrid, at 3 layers, loaded elastically (0.5 mm of grip travel, about
# 2.4 kN a bolt, well below the 5.6 kN of the one-bolt joint's first break): the end bolts'
# shares within 0.02 of the spring estimate (plates as bars, Huth's fastener flexibility with his
# constants for bolted composites; 0.02 is the end share's change when that flexibility is
# divided by three, the spread between Huth's constants for the material classes he fitted, and
# none are fitted for glass fibre), and the middle bolt carrying less than either end bolt (the
# estimate's ordering, which even shares fail).
add_test(NAME validation.hybrid_3bolt_shares_against_spring_estimate
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_bolt_shares.py
                 $<TARGET_FILE:fdem> ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
                 ${CMAKE_CURRENT_BINARY_DIR}/validation_work/hybrid_3bolt_shares --bound 0.02
                 --set "Lattice/layers through thickness=3"
                 --set "Bond strength/calibrated ball radius=0"
                 --set "Loading/max grip displacement=0.0005")
set_tests_properties(validation.hybrid_3bolt_shares_against_spring_estimate PROPERTIES
                     LABELS validation TIMEOUT 300 PROCESSORS 2 RUN_SERIAL TRUE)
# The same joint with a particle patch round each bolt (12.5 mm: its washer and more than a ball
# spacing; the plates' elements between the patches do not interact) under the same bound: the
# estimate has no friction between the plates either.
add_test(NAME validation.hybrid_3bolt_patches_shares_against_spring_estimate
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_bolt_shares.py
                 $<TARGET_FILE:fdem> ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
                 ${CMAKE_CURRENT_BINARY_DIR}/validation_work/hybrid_3bolt_patches_shares --bound 0.02
                 --set "Lattice/layers through thickness=3"
                 --set "Bond strength/calibrated ball radius=0"
                 --set "Loading/max grip displacement=0.0005"
                 --set "Coupling/region=around axis" --set "Coupling/size=0.0125")
set_tests_properties(validation.hybrid_3bolt_patches_shares_against_spring_estimate PROPERTIES
                     LABELS validation TIMEOUT 300 PROCESSORS 2 RUN_SERIAL TRUE)
fdem_cli_test(run_threads_not_a_count unit 2
              "--threads 0: a whole number of threads, 1 or more"
              run ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm --threads 0 --output out)
fdem_cli_test(run_joint_patch_cuts_washer unit 2
              "Coupling/size = 0.011 m cuts a washer: each bolt's particle patch must hold its washer"
              run ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
              --set "Coupling/region=around axis" --set "Coupling/size=0.011" --output out)
fdem_cli_test(run_joint_patches_meet unit 2
              "the patches of bolts 0 and 1 leave a ligament of"
              run ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
              --set "Coupling/region=around axis" --set "Coupling/size=0.0145" --output out)
fdem_cli_test(run_joint_patch_centred_by_hand unit 2
              "Coupling/centre x, centre y: a lap joint's particle patches .region = around axis. are centred on its bolts"
              run ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
              --set "Coupling/region=around axis" --set "Coupling/size=0.0125"
              --set "Coupling/centre x=0.1" --output out)
fdem_cli_test(run_joint_holes_meet unit 2
              "Joint/pitch = 0.009 m: the holes of neighbouring columns meet"
              run ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
              --set "Joint/pitch=0.009" --set "Joint/end distance=0" --output out)
fdem_cli_test(run_joint_end_distance_mismatch unit 2
              "Joint/end distance = 0.03 m does not fit the plate: 3 columns at Joint/pitch = 0.03 m"
              run ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
              --set "Joint/end distance=0.03" --output out)

# The hybrid model's Coupling section: each bad entry refused by name and value, nothing written.
set(HOLE_HYBRID ${PROJECT_SOURCE_DIR}/apps/scenes/plate_hole_hybrid.prm)
fdem_cli_test(run_hybrid_zero_overlap unit 2
              "Coupling/overlap width = 0 m: the overlap must have a positive width"
              run ${HOLE_HYBRID} --set "Coupling/overlap width=0" --output out)
fdem_cli_test(run_hybrid_region_outside_the_plate unit 2
              "Coupling/size \\(the band's half length\\): the particle band \\[[0-9.e-]+, [0-9.e-]+\\] m with its overlap of [0-9.e-]+ m on each side leaves the plate"
              run ${HOLE_HYBRID} --set "Coupling/size=0.095" --output out)
fdem_cli_test(run_hybrid_disc_outside_the_plate unit 2
              "Coupling/size = 0.01 m with the overlap of [0-9.e-]+ m reaches past the plate's edge"
              run ${HOLE_HYBRID} --set "Coupling/region=around axis" --set "Coupling/size=0.01" --output out)
fdem_cli_test(run_hybrid_region_without_particles unit 2
              "Coupling: the particle region holds no ball of the lattice"
              run ${PROJECT_SOURCE_DIR}/apps/scenes/plate_longitudinal.prm --set "Scene/model=hybrid"
              --set "Coupling/region=around axis" --set "Coupling/centre x=0.1" --set "Coupling/centre y=0.02"
              --set "Coupling/size=0" --set "Coupling/overlap width=0.3" --set "Coupling/element size=0.3"
              --output out)
fdem_cli_test(run_hybrid_floor_zero unit 2 "Coupling/weight floor = 0 must lie in \\(0, 0.5\\]"
              run ${HOLE_HYBRID} --set "Coupling/weight floor=0" --output out)
fdem_cli_test(run_hybrid_floor_above_half unit 2 "weight floor.*0.7|0.7.*weight floor"
              run ${HOLE_HYBRID} --set "Coupling/weight floor=0.7" --output out)
fdem_cli_test(run_hybrid_elements_wider_than_the_overlap unit 2
              "Coupling/element size = [0-9.e-]+ m is larger than the overlap is wide"
              run ${HOLE_HYBRID} --set "Coupling/element size=8" --output out)
fdem_cli_test(run_hybrid_lumped_light_floor unit 2
              "Coupling/multipliers = lumped needs Coupling/weight floor >= 0.25 \\(got 0.001\\)"
              run ${HOLE_HYBRID} --set "Coupling/multipliers=lumped" --output out)
fdem_cli_test(run_hybrid_unknown_multipliers unit 2 "multipliers.*exact|exact.*multipliers"
              run ${HOLE_HYBRID} --set "Coupling/multipliers=exact" --output out)
set(JOINT_HYBRID ${PROJECT_SOURCE_DIR}/apps/scenes/joint_e25_hybrid.prm)
fdem_cli_test(run_hybrid_joint_band_misses_the_lap unit 2
              "Coupling/size: the particle-only band .* must hold the lap"
              run ${JOINT_HYBRID} --set "Coupling/size=0.02" --output out)
fdem_cli_test(run_hybrid_joint_band_reaches_a_grip unit 2
              "Coupling: the particle band .* reaches a grip \\(Loading/grip length = 0.05 m"
              run ${JOINT_HYBRID} --set "Coupling/size=0.06" --output out)
# A patch whose edge runs within an element of a plate's end (27 mm round the 25 mm joint's bolt).
fdem_cli_test(run_hybrid_joint_patch_grazes_an_edge unit 2
              "Coupling/size = 0.027 m: the patch of bolt 0 grazes a plate's edge"
              run ${JOINT_HYBRID} --set "Coupling/region=around axis" --output out)
fdem_cli_test(run_bad_grip_mode unit 2 "Loading/grip mode=vice.*vice"
              run ${HOLE} --set "Loading/grip mode=vice" --output out)
fdem_cli_test(run_fracture_energy_below_brittle unit 2
              "Bond strength/xy/fracture energy = 100 J/m\\^2 is below the brittle bond's work to break, strength\\^2 / \\(2 k\\) = [0-9.]+ J/m\\^2"
              run ${HOLE} --set "Bond strength/xy/fracture energy=100" --output out)
fdem_cli_test(run_grips_do_not_fit unit 2 "Loading/grip length = 0.15 m: two grips do not fit"
              run ${HOLE} --set "Loading/grip length=0.15" --output out)

# check_run.cmake's own checks, on a made-up summary.json: a number in its bounds passes, one
# outside them fails, and a null (NaN is written as null), a non-number or a missing entry fails
# whatever the bounds (CMake reads a null as an empty string, which no comparison catches).
function(check_run_test name regex)
  add_test(NAME unit.check_run_${name}
           COMMAND ${CMAKE_COMMAND} -DSUMMARY=${DATA}/summaries/failed_plate.json ${ARGN}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_run.cmake)
  set_tests_properties(unit.check_run_${name} PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
check_run_test(in_range "peak_load_N = 18950.0 within \\[18e3, 20e3\\]"
               -DPEAK_LOAD_MIN=18e3 -DPEAK_LOAD_MAX=20e3)
check_run_test(out_of_range "peak_load_N = 18950.0 outside \\[19e3, 20e3\\]"
               -DPEAK_LOAD_MIN=19e3 -DPEAK_LOAD_MAX=20e3)
check_run_test(null "equilibrium_peak_load_N = '' is not a number"
               -DEQUILIBRIUM_PEAK_LOAD_MIN=0 -DEQUILIBRIUM_PEAK_LOAD_MAX=1e9)
check_run_test(nan_text "gauge_modulus_Pa = 'NaN' is not a number" -DGAUGE_MODULUS_MIN=0)
check_run_test(missing "peak_stress_Pa is missing from summary.json" -DPEAK_STRESS_MAX=1e9)
check_run_test(null_share "broken_bonds.interlaminar = '' is not a number"
               -DINTERLAMINAR_PERMILLE_MAX=150)

# The continuum plates (Scene/model = fem), coarse: the plain plate's gauge modulus is E1 (17.46 GPa)
# to four digits; the holed coupon reports its stress concentration; a gmsh mesh from meshes/plate.geo
# gives the same plate; a bad mesh file, or one without the loaded end, is refused by name.
set(SCENES ${PROJECT_SOURCE_DIR}/apps/scenes)
fdem_cli_test(fem_plain_plate validation 0 "gauge modulus 17\\.46 GPa"
              run ${SCENES}/plate_longitudinal_fem.prm --set "Mesh/element size=0.004" --output out)
fdem_cli_test(fem_hole_coupon validation 0 "stress concentration [0-9.]+ \\(Lekhnitskii, infinite plate: 3\\.98"
              run ${SCENES}/plate_hole_fem.prm --set "Mesh/element size=0.002" --set "Mesh/degree=1"
              --output out)
# Local refinement round the hole: the orthotropic scene at one level runs and reports Lekhnitskii's
# value with Tan's finite-width factor; refinement without a hole, on a gmsh file or in another
# model is refused by name.
fdem_cli_test(fem_hole_refined unit 0
              "stress concentration [0-9.]+ \\(Lekhnitskii, infinite plate: 6\\.75[0-9]*; with Tan's finite-width factor: 6\\.82"
              run ${SCENES}/plate_hole_orthotropic_fem.prm --set "Mesh/hole refinements=1" --output out)
fdem_cli_test(fem_refinement_without_hole unit 2
              "Mesh/hole refinements = 2 needs a hole: Geometry/hole diameter = 0"
              run ${SCENES}/plate_longitudinal_fem.prm --set "Mesh/hole refinements=2" --output out)
fdem_cli_test(fem_refinement_of_a_file unit 2
              "Mesh/hole refinements = 1 refines a generated mesh, not Mesh/file = plate.msh"
              run ${SCENES}/plate_hole_fem.prm --set "Mesh/hole refinements=1" --set "Mesh/file=plate.msh"
              --output out)
fdem_cli_test(fem_refinement_in_dem unit 2
              "Mesh/hole refinements = 1 applies to Scene/model = fem only \\(got dem\\)"
              run ${HOLE} --set "Mesh/hole refinements=1" --output out)
fdem_cli_test(fem_bad_mesh_file unit 2 "Mesh/file: mesh file '.*no_such\\.msh' cannot be opened"
              run ${SCENES}/plate_longitudinal_fem.prm --set "Mesh/file=no_such.msh" --output out)
if(FDEM_GMSH)
  set(FDEM_CLI_GEO "-setnumber;h;0.004;${PROJECT_SOURCE_DIR}/meshes/plate.geo")
  fdem_cli_test(fem_gmsh_plate validation 0 "gauge modulus 17\\.46 GPa"
                run ${SCENES}/plate_longitudinal_fem.prm --set "Mesh/file=${CMAKE_CURRENT_BINARY_DIR}/cli_work/fem_gmsh_plate/mesh.msh" --output out)
  set(FDEM_CLI_GEO "${CMAKE_CURRENT_SOURCE_DIR}/data/plate_without_loaded_end.geo")
  fdem_cli_test(fem_mesh_without_boundary unit 2 "has no boundary with id 2"
                run ${SCENES}/plate_longitudinal_fem.prm --set "Mesh/file=${CMAKE_CURRENT_BINARY_DIR}/cli_work/fem_mesh_without_boundary/mesh.msh" --output out)
  unset(FDEM_CLI_GEO)
endif()

# Input hardening: the holed plate's scene and material file mutated 76 ways
# (truncated, duplicated subsections and entries, trailing characters, numbers beyond a double or
# an int, NaN and infinities, empty values, binary bytes, very long lines and names, unbalanced
# subsections, bad includes): each must end with exit status 2, an error message, and nothing
# written; a crash, a hang or a run fails the case (tests/scripts/test_mutated_input.py).
add_test(NAME cli.mutated_scenes_are_refused_cleanly
         COMMAND ${FDEM_SCRIPT_PYTHON} ${PROJECT_SOURCE_DIR}/tests/scripts/test_mutated_input.py
                 --fdem $<TARGET_FILE:fdem> --root ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.mutated_scenes_are_refused_cleanly PROPERTIES LABELS unit TIMEOUT 600)

# The installable library and an out-of-tree extension of it (a new ExternalBody and its scene):
# installed into a scratch prefix, the example built against the package and run
# (cli/check_install.cmake).
add_test(NAME cli.installed_package_builds_an_out_of_tree_example
         COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work/install
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_install.cmake)
set_tests_properties(cli.installed_package_builds_an_out_of_tree_example PROPERTIES
                     LABELS unit TIMEOUT 600 RUN_SERIAL TRUE)

# Checkpoint and restart: the 25 mm joint at 2 layers (bonds breaking, the bolt tilting, the
# plates in contact: every kind of state) killed with SIGKILL after a checkpoint and resumed, and
# stopped by SIGTERM and resumed, ends with the uninterrupted run's curve, broken bonds, bolt
# loads, final state, snapshot index and summary, bit for bit (the SIGTERM case resumed on one
# thread of the scene's two; tests/scripts/test_checkpoint_resume.py; about half a minute).
add_test(NAME cli.killed_run_resumes_bit_for_bit
         COMMAND ${FDEM_SCRIPT_PYTHON} ${PROJECT_SOURCE_DIR}/tests/scripts/test_checkpoint_resume.py
                 --fdem $<TARGET_FILE:fdem> --scene ${PROJECT_SOURCE_DIR}/apps/scenes/joint_e25.prm
                 --work ${CMAKE_CURRENT_BINARY_DIR}/cli_work/checkpoint_resume
                 --set "Lattice/layers through thickness=2"
                 --set "Bond strength/calibrated ball radius=0"
                 --set Output/snapshots=3 --set Output/plots=false)
set_tests_properties(cli.killed_run_resumes_bit_for_bit PROPERTIES LABELS unit TIMEOUT 600
                     PROCESSORS 2 RUN_SERIAL TRUE)

# The same for the hybrid 25 mm joint at 2 layers: the continuum's vectors (displacement,
# velocities, forces) saved beside the particles' and the handshake's sums, the resumed run the
# uninterrupted one bit for bit (about a minute).
add_test(NAME cli.killed_hybrid_run_resumes_bit_for_bit
         COMMAND ${FDEM_SCRIPT_PYTHON} ${PROJECT_SOURCE_DIR}/tests/scripts/test_checkpoint_resume.py
                 --fdem $<TARGET_FILE:fdem>
                 --scene ${PROJECT_SOURCE_DIR}/apps/scenes/joint_e25_hybrid.prm
                 --work ${CMAKE_CURRENT_BINARY_DIR}/cli_work/checkpoint_resume_hybrid
                 --set "Lattice/layers through thickness=2"
                 --set "Bond strength/calibrated ball radius=0"
                 --set Output/snapshots=3 --set Output/plots=false)
set_tests_properties(cli.killed_hybrid_run_resumes_bit_for_bit PROPERTIES LABELS unit TIMEOUT 600
                     PROCESSORS 2 RUN_SERIAL TRUE)

# The three-bolt hybrid joint and the hybrid holed plate at 3 layers, each on one process and on
# two (mpirun: the particles and the cells round the overlaps on process 0, the rest of the
# continuum on process 1), and a two-bolt joint whose two particle patches two processes hold one
# each: the same curve, broken bonds, bolt loads and capacity to the last bit, snapshots of the
# same sizes. The grip at 1 m/s and the stop at 0.8 of the peak keep it short
# (the test is of the partition, not of the capacities).
add_test(NAME cli.hybrid_runs_on_two_processes_are_bit_for_bit
         COMMAND ${FDEM_SCRIPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/check_mpi_hybrid.py
                 $<TARGET_FILE:fdem> ${FDEM_MPIEXEC}
                 ${PROJECT_SOURCE_DIR}/apps/scenes/joint_3bolt_hybrid.prm
                 ${PROJECT_SOURCE_DIR}/apps/scenes/plate_hole_hybrid.prm
                 ${PROJECT_SOURCE_DIR}/apps/scenes/wave_hybrid.prm
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_work/hybrid_on_two_processes
                 --set "Lattice/layers through thickness=3"
                 --set "Bond strength/calibrated ball radius=0"
                 --set "Loading/grip velocity=1" --set "Loading/stop load fraction=0.8"
                 # two bolts 60 mm apart, a 13 mm patch round each with an overlap of two
                 # spacings: two patches, which two processes hold one each; 8000 steps (the
                 # first bond breaks at step 3156)
                 --patches "Joint/bolt columns=2" --patches "Joint/pitch=0.06"
                 --patches "Coupling/region=around axis" --patches "Coupling/size=0.013"
                 --patches "Coupling/overlap width=2" --patches "Loading/max steps=8000")
set_tests_properties(cli.hybrid_runs_on_two_processes_are_bit_for_bit PROPERTIES
                     LABELS verification PROCESSORS 2 RUN_SERIAL TRUE TIMEOUT 600)
