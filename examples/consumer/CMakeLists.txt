# A program of your own that uses an installed tactile (doc/build.md):
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/your/prefix
#   cmake --build build-consumer && build-consumer/c2m_of_mesh REFERENCE.stl COMPARED.stl
# It is a separate project: it sees tactile only through find_package.
cmake_minimum_required(VERSION 3.18)
project(tactile_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tactile 0.1 CONFIG REQUIRED COMPONENTS geom eval)

add_executable(c2m_of_mesh c2m_of_mesh.cpp)
target_link_libraries(c2m_of_mesh PRIVATE tactile::eval)
