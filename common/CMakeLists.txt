# common: small, dependency-light pieces every model uses. No deal.II here, so dem/ can link it.
add_library(fdem_common
  elastic_constants.cc
  results_writer.cc
)
target_include_directories(fdem_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fdem_common PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_options(fdem_common PRIVATE ${FDEM_WARNINGS})
