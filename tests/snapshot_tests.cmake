# Particle snapshots (HDF5 + XDMF) and the plots of a run. Included from tests/CMakeLists.txt.

# The snapshot unit test: like fdem_test_executable, with a "snapshot." prefix on the ctest names
# so that `ctest -R snapshot` selects them. It reads the .h5 files back itself, hence fdem_hdf5.
add_executable(fdem_snapshot_tests unit/test_particle_snapshot.cc)
target_link_libraries(fdem_snapshot_tests PRIVATE fdem_common fdem_hdf5 GTest::gtest GTest::gtest_main)
target_compile_options(fdem_snapshot_tests PRIVATE ${FDEM_WARNINGS})
target_compile_definitions(fdem_snapshot_tests PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fdem_snapshot_tests TEST_PREFIX "snapshot." PROPERTIES LABELS unit
                     DISCOVERY_TIMEOUT 60)

# apps/scripts/plot_run.py needs matplotlib and numpy: Debian's python3 has them (setup.sh installs
# python3-matplotlib); a pyenv or venv python3 earlier on PATH may not, so the path is explicit.
set(FDEM_PLOT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib for apps/scripts/plot_run.py")
set(_fdem_plot_script ${PROJECT_SOURCE_DIR}/apps/scripts/plot_run.py)
set(_fdem_plot_work ${CMAKE_CURRENT_BINARY_DIR}/plot_work)

# The sample run (tests/data/sample_run) copied to a scratch directory and plotted: both PNGs must
# exist and be non-empty, and nothing may be written into the source tree.
add_test(NAME plot.sample_run
         COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && cp -R \"$2/.\" \"$1\" && \"$3\" \"$4\" \"$1\" && test -s \"$1/load_displacement.png\" && test -s \"$1/damage_map.png\""
                 sh ${_fdem_plot_work}/sample_run ${CMAKE_CURRENT_SOURCE_DIR}/data/sample_run
                 ${FDEM_PLOT_PYTHON} ${_fdem_plot_script})

# An empty directory: exit status 2 and a message naming the missing file, no traceback, no PNG.
add_test(NAME plot.missing_file
         COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && out=$(\"$2\" \"$3\" \"$1\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q 'summary.json' && ! echo \"$out\" | grep -q Traceback && test -z \"$(ls \"$1\")\""
                 sh ${_fdem_plot_work}/missing_file ${FDEM_PLOT_PYTHON} ${_fdem_plot_script})

# A CSV that lacks a column: exit status 2 and a message naming the column and the file.
add_test(NAME plot.missing_column
         COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && cp -R \"$2/.\" \"$1\" && sed -i '1s/,load_N,/,force,/' \"$1/load_displacement.csv\" && out=$(\"$3\" \"$4\" \"$1\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q 'load_N' && echo \"$out\" | grep -q 'load_displacement.csv' && ! echo \"$out\" | grep -q Traceback"
                 sh ${_fdem_plot_work}/missing_column ${CMAKE_CURRENT_SOURCE_DIR}/data/sample_run
                 ${FDEM_PLOT_PYTHON} ${_fdem_plot_script})

set_tests_properties(plot.sample_run plot.missing_file plot.missing_column PROPERTIES LABELS unit)
