# apps: the input layer (deal.II ParameterHandler structs, one per subsection) and the `fdem`
# command line.
add_library(fdem_input
  input/parameter_file.cc
  input/material_parameters.cc
  input/scene_parameters.cc
  input/options.cc
  input/engine_names.cc
)
target_include_directories(fdem_input PUBLIC ${PROJECT_SOURCE_DIR})
# The engine's enums and their names (the options' spellings, apps/input/options.h).
target_link_libraries(fdem_input PUBLIC fdem_coupling fdem_dem fdem_common)
target_compile_options(fdem_input PRIVATE ${FDEM_WARNINGS})
fdem_use_deal_ii(fdem_input)

add_library(fdem_commands
  commands/command_line.cc
  commands/calibrate_command.cc
  commands/template_command.cc
  commands/run_command.cc
  commands/particle_setup.cc
  commands/tension_report.cc
  commands/run_checkpoints.cc
  commands/joint_report.cc
  commands/particle_run.cc
  commands/hybrid_run.cc
  commands/hybrid_joint_run.cc
  commands/wave_run.cc
  commands/fem_plate_run.cc
)
target_include_directories(fdem_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fdem_commands PUBLIC fdem_input fdem_coupling fdem_fem fdem_dem fdem_common)
target_compile_options(fdem_commands PRIVATE ${FDEM_WARNINGS})
target_compile_definitions(fdem_commands PRIVATE FDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
fdem_use_deal_ii(fdem_commands)

add_executable(fdem fdem.cc)
target_link_libraries(fdem PRIVATE fdem_commands)
target_compile_options(fdem PRIVATE ${FDEM_WARNINGS})
fdem_use_deal_ii(fdem)

# Benchmarks (Google Benchmark): dem_bench.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
