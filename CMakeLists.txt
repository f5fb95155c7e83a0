cmake_minimum_required(VERSION 3.22)
project(fdem LANGUAGES CXX VERSION 0.1.0)

# ---------------------------------------------------------------------------
# Hybrid FEM-DEM framework for FRP plates and bolted lap joints.
# Arrows point one way: apps -> coupling -> {fem, dem} -> common.
# ---------------------------------------------------------------------------

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Debug or Release" FORCE)
endif()
if(NOT CMAKE_BUILD_TYPE MATCHES "^(Debug|Release)$")
  message(FATAL_ERROR "CMAKE_BUILD_TYPE must be Debug or Release (deal.II ships both), got '${CMAKE_BUILD_TYPE}'")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(FDEM_CCACHE ccache)
if(FDEM_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${FDEM_CCACHE})
endif()

# --- dependencies ----------------------------------------------------------
find_package(deal.II 9.4 QUIET HINTS ${DEAL_II_DIR} $ENV{DEAL_II_DIR})
if(NOT deal.II_FOUND)
  message(FATAL_ERROR "deal.II >= 9.4 not found. Run ./setup.sh (installs Debian's libdeal.ii-dev) "
                      "or pass -DDEAL_II_DIR=<prefix>.")
endif()
# The imported targets deal.ii / deal.ii.g (with their Trilinos, MPI, HDF5 ... link interface).
if(NOT TARGET ${DEAL_II_TARGET_RELEASE})
  include(${DEAL_II_TARGET_CONFIG})
endif()
set(_fdem_missing "")
foreach(_feature TRILINOS MPI HDF5 GMSH P4EST)
  if(NOT DEAL_II_WITH_${_feature})
    list(APPEND _fdem_missing ${_feature})
  endif()
endforeach()
if(_fdem_missing)
  message(FATAL_ERROR "deal.II at ${DEAL_II_PATH} was built without: ${_fdem_missing}. "
                      "fdem needs deal.II with Trilinos, MPI, HDF5, gmsh and p4est (Debian's libdeal.ii-dev has them).")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)

# deal.II for one target, with the keyword signature of target_link_libraries (deal.II's own
# DEAL_II_SETUP_TARGET uses the plain one and cannot be mixed). Its flags (-g -O2 ...) are not
# copied: only its include directories, its definitions and the matching debug/release library.
function(fdem_use_deal_ii target)
  target_include_directories(${target} SYSTEM PUBLIC ${DEAL_II_INCLUDE_DIRS})
  target_compile_definitions(${target} PUBLIC ${DEAL_II_USER_DEFINITIONS}
                             $<$<CONFIG:Debug>:${DEAL_II_USER_DEFINITIONS_DEBUG}>)
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_link_libraries(${target} PUBLIC ${DEAL_II_TARGET_DEBUG})
  else()
    target_link_libraries(${target} PUBLIC ${DEAL_II_TARGET_RELEASE})
  endif()
endfunction()

# Warnings for our own code only.
# -Wno-psabi: the bond loop's four-lane vectors (dem/simd.h) warn that their calling convention
# differs without AVX; every function that takes or returns one is inlined, so none crosses a call.
set(FDEM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter -Wno-psabi)

# AddressSanitizer + UndefinedBehaviorSanitizer for our own code (deal.II, Trilinos and OpenMPI
# stay as Debian built them): `./setup.sh test` builds the unit and verification tests so in
# build-sanitize/ and runs them (setup.sh, the sanitizer step).
option(FDEM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(FDEM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- libraries -------------------------------------------------------------
add_subdirectory(common)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(coupling)
add_subdirectory(apps)

# --- the installable library -------------------------------------------------
# `cmake --install build --prefix P` gives the CMake package fdem (P/lib/cmake/fdem): the targets
# fdem::common, fdem::dem, fdem::fem, fdem::coupling, their headers under P/include/fdem (included
# as "dem/bonds.h" etc.), and the fdem executable. A research extension builds against it out of
# the tree (examples/rigid_wall; docs/developer_guide.md, Extending the models).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
foreach(_fdem_lib common dem fem coupling)
  set_target_properties(fdem_${_fdem_lib} PROPERTIES EXPORT_NAME ${_fdem_lib})
  install(DIRECTORY ${_fdem_lib}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdem/${_fdem_lib}
          FILES_MATCHING PATTERN "*.h")
endforeach()
set_target_properties(fdem_hdf5 PROPERTIES EXPORT_NAME hdf5)
install(FILES ${PROJECT_BINARY_DIR}/generated/common/results_columns.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdem/common)
install(TARGETS fdem_common fdem_hdf5 fdem_dem fdem_fem fdem_coupling EXPORT fdemTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fdem)
install(TARGETS fdem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The gmsh geometry the continuum meshes the joints' plates from (fem/plate_mesh.cc finds it
# beside the installed library when the source tree is gone).
install(FILES meshes/lap_joint_plates.geo DESTINATION ${CMAKE_INSTALL_DATADIR}/fdem/meshes)
install(EXPORT fdemTargets NAMESPACE fdem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fdem)
configure_package_config_file(cmake/fdemConfig.cmake.in ${PROJECT_BINARY_DIR}/fdemConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fdem)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fdemConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fdemConfig.cmake ${PROJECT_BINARY_DIR}/fdemConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/fdem)

option(FDEM_BUILD_TESTS "Build the test suite" ON)
if(FDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
