# Engine dynamics (wave speed, energy conservation, thread determinism). Included from
# tests/CMakeLists.txt.
fdem_test_executable(fdem_dynamics_tests verification
  verification/test_dynamics.cc
)
target_link_libraries(fdem_dynamics_tests PRIVATE fdem_dem)
