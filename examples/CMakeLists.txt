# A standalone consumer of the installed dupin package (scripts/package_example.sh builds it in CI):
#   cmake --install build --prefix /opt/dupin
#   cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=/opt/dupin && cmake --build build-example
cmake_minimum_required(VERSION 3.20)
project(dupin_example LANGUAGES CXX)

find_package(dupin 0.1 CONFIG REQUIRED)

add_executable(remesh_openmesh remesh_openmesh.cpp)
target_link_libraries(remesh_openmesh PRIVATE dupin::pipeline)
