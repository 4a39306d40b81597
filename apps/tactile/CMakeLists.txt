# The `tactile` command: one file per subcommand (cmd_*.cpp), main.cpp wires them.
#
# Two executables share the same sources. `tactile` has every command that needs no
# LibTorch; `tactile-ml` (TACTILE_WITH_ML) has all commands, those of ml/ too (rl, texture,
# pipeline, ...). `tactile rl ...` re-executes itself as the `tactile-ml` beside it, so that
# the other commands do not pay LibTorch's start-up (about 1.4 s per call here). The other
# heavy libraries (OpenCASCADE, ROS, PCL, libfreenect) are modules that the libraries load
# on demand (tactile/geom/optional_part.hpp).
file(GLOB TACTILE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TACTILE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/commands.cpp
                                     ${CMAKE_CURRENT_SOURCE_DIR}/allocator.cpp)
if(NOT TACTILE_WITH_ROS)  # `tactile ros session` starts the libros nodes
  list(REMOVE_ITEM TACTILE_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_ros.cpp)
endif()

add_library(tactile_cli_core OBJECT ${TACTILE_CLI_SOURCES})
tactile_warnings(tactile_cli_core)
target_compile_definitions(tactile_cli_core PUBLIC TACTILE_VERSION="${PROJECT_VERSION}")
target_include_directories(tactile_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tactile_cli_core PUBLIC tactile::geom tactile::eval tactile::sense
                                              CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(tactile main.cpp commands.cpp allocator.cpp)
tactile_warnings(tactile)
target_link_libraries(tactile PRIVATE tactile_cli_core)
# mimalloc replaces malloc in `tactile` (and so for every library it loads) and puts large
# buffers on huge pages: allocator.hpp says why, doc/benchmarks.md what it changes. Not with
# the sanitizers, which bring their own allocator.
if(TACTILE_WITH_MIMALLOC)
  target_link_libraries(tactile PRIVATE mimalloc)
  target_compile_definitions(tactile PRIVATE TACTILE_MIMALLOC=1)
endif()
if(TACTILE_WITH_ML)
  target_compile_definitions(tactile PRIVATE TACTILE_ML_EXECUTABLE=1)
endif()
if(TACTILE_WITH_ROS)  # commands.cpp registers `tactile ros`
  target_compile_definitions(tactile PRIVATE TACTILE_ROS=1)
endif()
tactile_uses_parts(tactile)
install(TARGETS tactile RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT core)

if(TACTILE_WITH_ML)
  file(GLOB TACTILE_ML_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ml/*.cpp)
  # `tactile pipeline` (ml/cmd_pipeline.cpp) and its stages, report and embedded three.js.
  file(GLOB TACTILE_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp)
  include(${PROJECT_SOURCE_DIR}/cmake/three_js.cmake)
  find_package(yaml-cpp REQUIRED)
  add_executable(tactile-ml main.cpp commands.cpp allocator.cpp ${TACTILE_ML_SOURCES}
                            ${TACTILE_PIPELINE_SOURCES} ${TACTILE_THREE_JS_CPP})
  tactile_warnings(tactile-ml)
  target_compile_definitions(tactile-ml PRIVATE TACTILE_ML=1)
  if(TACTILE_WITH_ROS)
    target_compile_definitions(tactile-ml PRIVATE TACTILE_ROS=1)
  endif()
  target_link_libraries(tactile-ml PRIVATE tactile_cli_core tactile::rl tactile::classify
                                           yaml-cpp)
  tactile_uses_parts(tactile-ml)
  install(TARGETS tactile-ml RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT ml)
endif()
