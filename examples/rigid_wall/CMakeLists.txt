# An out-of-tree extension of fdem: a new ExternalBody (a rigid wall) and a scene that uses it,
# built against the installed package:
#   cmake --install build --prefix /tmp/fdem
#   cmake -S examples/rigid_wall -B /tmp/rigid_wall -Dfdem_DIR=/tmp/fdem/lib/cmake/fdem
#   cmake --build /tmp/rigid_wall && /tmp/rigid_wall/rigid_wall examples/rigid_wall/rigid_wall.prm
cmake_minimum_required(VERSION 3.22)
project(fdem_rigid_wall LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fdem 0.1 REQUIRED)

add_executable(rigid_wall rigid_wall.cc main.cc)
# fdem::dem is the particle engine; deal.II's ParameterHandler reads the scene (fdem::fem brings
# deal.II's headers and library).
target_link_libraries(rigid_wall PRIVATE fdem::dem fdem::fem)
