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
fdem_cli_test(bad_lattice unit 2 "lattice kind 'hex' is not known"
              calibrate ${MAT} --lattice hex --output out)
