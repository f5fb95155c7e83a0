# common: small, dependency-light pieces every model uses. No deal.II here, so dem/ can link it.
add_library(fdem_common
  elastic_constants.cc
  results_writer.cc
  particle_snapshot.cc
  checkpoint_file.cc
  lanczos.cc
  tension_loading.cc
)
target_include_directories(fdem_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                $<INSTALL_INTERFACE:include/fdem>)
target_link_libraries(fdem_common PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)

# The CSV files' columns, stated once in results_columns.txt (the plots read it too): the header
# common/results_columns.h, one constant `<file>_columns` per file, made when CMake configures
# (and again whenever the text changes).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/results_columns.txt)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/results_columns.txt _fdem_column_lines
     REGEX "^[a-z_]+\\.csv: ")
set(FDEM_RESULTS_COLUMNS "")
foreach(_fdem_line IN LISTS _fdem_column_lines)
  string(REGEX MATCH "^([a-z_]+)\\.csv: (.*)$" _fdem_match "${_fdem_line}")
  string(APPEND FDEM_RESULTS_COLUMNS
         "/// ${CMAKE_MATCH_1}.csv\ninline constexpr const char* ${CMAKE_MATCH_1}_columns = \"${CMAKE_MATCH_2}\";\n")
endforeach()
configure_file(results_columns.h.in ${PROJECT_BINARY_DIR}/generated/common/results_columns.h @ONLY)
target_include_directories(fdem_common PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
target_compile_options(fdem_common PRIVATE ${FDEM_WARNINGS})

# HDF5 for the particle snapshots (particle_snapshot.cc), used serially through its C API. It must
# be the very build that deal.II links, Debian's OpenMPI one: two HDF5 builds in one process break.
# Its hdf5.h includes mpi.h, hence the OpenMPI include directories. Only particle_snapshot.cc
# includes hdf5.h, so this is a private dependency of fdem_common; a target that reads the files
# itself (the snapshot test) links fdem_hdf5 too.
set(FDEM_HDF5_INCLUDE_DIR /usr/include/hdf5/openmpi CACHE PATH
    "hdf5.h of the HDF5 build deal.II links (Debian: the OpenMPI one)")
set(FDEM_HDF5_LIBRARY /usr/lib/x86_64-linux-gnu/hdf5/openmpi/libhdf5.so CACHE FILEPATH
    "libhdf5 of the HDF5 build deal.II links (Debian: the OpenMPI one)")
set(FDEM_MPI_INCLUDE_DIRS
    /usr/lib/x86_64-linux-gnu/openmpi/include /usr/lib/x86_64-linux-gnu/openmpi/include/openmpi
    CACHE STRING "mpi.h for the HDF5 header (Debian's OpenMPI)")
set(FDEM_MPI_LIBRARY /usr/lib/x86_64-linux-gnu/openmpi/lib/libmpi.so CACHE FILEPATH
    "libmpi of the MPI that the HDF5 build uses")
foreach(_fdem_path ${FDEM_HDF5_INCLUDE_DIR}/hdf5.h ${FDEM_HDF5_LIBRARY} ${FDEM_MPI_LIBRARY})
  if(NOT EXISTS ${_fdem_path})
    message(FATAL_ERROR "${_fdem_path} not found: the particle snapshots need Debian's OpenMPI HDF5 "
                        "(libhdf5-openmpi-dev, which libdeal.ii-dev pulls in; ./setup.sh installs it) "
                        "or -DFDEM_HDF5_INCLUDE_DIR=... -DFDEM_HDF5_LIBRARY=...")
  endif()
endforeach()
# Guard against the two-builds trap: the library chosen here must be one deal.II links.
file(REAL_PATH ${FDEM_HDF5_LIBRARY} _fdem_hdf5_real)
set(_fdem_hdf5_in_deal_ii OFF)
foreach(_fdem_lib ${DEAL_II_LIBRARIES_RELEASE})
  if(_fdem_lib MATCHES "hdf5" AND EXISTS ${_fdem_lib})
    file(REAL_PATH ${_fdem_lib} _fdem_lib_real)
    if(_fdem_lib_real STREQUAL _fdem_hdf5_real)
      set(_fdem_hdf5_in_deal_ii ON)
    endif()
  endif()
endforeach()
if(NOT _fdem_hdf5_in_deal_ii)
  message(FATAL_ERROR "FDEM_HDF5_LIBRARY=${FDEM_HDF5_LIBRARY} is not the HDF5 that deal.II links "
                      "(see DEAL_II_LIBRARIES_RELEASE); two HDF5 builds in one process break. "
                      "Point FDEM_HDF5_LIBRARY and FDEM_HDF5_INCLUDE_DIR at deal.II's HDF5.")
endif()

add_library(fdem_hdf5 INTERFACE)
target_include_directories(fdem_hdf5 SYSTEM INTERFACE ${FDEM_HDF5_INCLUDE_DIR} ${FDEM_MPI_INCLUDE_DIRS})
target_link_libraries(fdem_hdf5 INTERFACE ${FDEM_HDF5_LIBRARY} ${FDEM_MPI_LIBRARY})
target_link_libraries(fdem_common PRIVATE fdem_hdf5)
