# libFuzzer targets, one per parser (configure with CC=clang CXX=clang++ -DTACTILE_FUZZ=ON).
# Each target gets a ctest test labelled `fuzz` that runs it for a bounded time on its
# committed seed corpus: `ctest -L fuzz`.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TACTILE_FUZZ=ON needs clang (libFuzzer): CC=clang CXX=clang++")
endif()

set(TACTILE_FUZZ_SANITIZERS address,undefined)
set(TACTILE_FUZZ_COMPILE_FLAGS -g -O1 -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

# libgeom once more, instrumented for coverage and sanitizers: a fuzzer only steers into
# code that carries libFuzzer's coverage counters. Sources and dependencies are taken from
# tactile_geom itself so that the two cannot drift apart; being a static library, only the
# objects a fuzzer references are linked into it.
get_target_property(_geom_sources tactile_geom SOURCES)
get_target_property(_geom_links tactile_geom LINK_LIBRARIES)
add_library(tactile_geom_fuzz STATIC EXCLUDE_FROM_ALL ${_geom_sources})
target_include_directories(tactile_geom_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/libgeom/include)
target_include_directories(tactile_geom_fuzz SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(tactile_geom_fuzz PUBLIC ${_geom_links})
target_compile_options(tactile_geom_fuzz PRIVATE
  -fsanitize=fuzzer-no-link,${TACTILE_FUZZ_SANITIZERS} ${TACTILE_FUZZ_COMPILE_FLAGS})
tactile_warnings(tactile_geom_fuzz)

# tactile_add_fuzzer(NAME SOURCE CORPUS_DIR): builds fuzzer NAME from SOURCE against the
# instrumented libgeom and registers ctest `fuzz.NAME` (30 s, 2 GB). CORPUS_DIR holds the
# committed seeds and is only read; new inputs go to a corpus folder in the build tree,
# the mutations are seeded (-seed=1) so that a CI run repeats,
# crash files to the build folder of the target.
function(tactile_add_fuzzer name source corpus_dir)
  add_executable(${name} ${source})
  tactile_warnings(${name})
  target_compile_options(${name} PRIVATE
    -fsanitize=fuzzer,${TACTILE_FUZZ_SANITIZERS} ${TACTILE_FUZZ_COMPILE_FLAGS})
  # --as-needed: shared libraries libgeom lists but this parser never calls stay unlinked.
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${TACTILE_FUZZ_SANITIZERS}
                      -Wl,--as-needed)
  target_link_libraries(${name} PRIVATE tactile_geom_fuzz)
  set(work_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${work_corpus})
  add_test(NAME fuzz.${name}
           COMMAND ${name} -seed=1 -max_total_time=30 -rss_limit_mb=2048
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}-
                   ${work_corpus} ${corpus_dir})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

tactile_add_fuzzer(fuzz_stl ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_stl.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/stl)
tactile_add_fuzzer(fuzz_ply ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_ply.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/ply)
# The PLY parser is private to libgeom (read_mesh dispatches to it by extension).
target_include_directories(fuzz_ply PRIVATE ${CMAKE_SOURCE_DIR}/libgeom/src)
tactile_add_fuzzer(fuzz_contacts_csv ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_contacts_csv.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/contacts)

# libeval's cloud readers, instrumented like libgeom above. Only the cloud I/O sources: the
# rest of libeval (registration, heat maps) is not needed by these parsers and would
# cost minutes to compile a second time.
set(_cloud_io_sources cloud_io.cpp ply_reader.cpp ply_cloud_writer.cpp
                      pcd_header.cpp pcd_io.cpp xyz_io.cpp)
list(TRANSFORM _cloud_io_sources PREPEND ${CMAKE_SOURCE_DIR}/libeval/src/)
add_library(tactile_cloud_io_fuzz STATIC EXCLUDE_FROM_ALL ${_cloud_io_sources})
target_include_directories(tactile_cloud_io_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/libeval/include
                                                        ${CMAKE_SOURCE_DIR}/libeval/src)
find_package(liblzf REQUIRED CONFIG)
target_link_libraries(tactile_cloud_io_fuzz PUBLIC tactile_geom_fuzz liblzf::liblzf)
target_compile_options(tactile_cloud_io_fuzz PRIVATE
  -fsanitize=fuzzer-no-link,${TACTILE_FUZZ_SANITIZERS} ${TACTILE_FUZZ_COMPILE_FLAGS})
tactile_warnings(tactile_cloud_io_fuzz)

tactile_add_fuzzer(fuzz_cloud_ply ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cloud_ply.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/cloud_ply)
target_link_libraries(fuzz_cloud_ply PRIVATE tactile_cloud_io_fuzz)
tactile_add_fuzzer(fuzz_pcd ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_pcd.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/pcd)
target_link_libraries(fuzz_pcd PRIVATE tactile_cloud_io_fuzz)

# libsense's recording reader, instrumented the same way (only the CSV sources).
add_library(tactile_recording_fuzz STATIC EXCLUDE_FROM_ALL
            ${CMAKE_SOURCE_DIR}/libsense/src/recording_csv.cpp)
target_include_directories(tactile_recording_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/libsense/include)
target_link_libraries(tactile_recording_fuzz PUBLIC tactile_geom_fuzz)
target_compile_options(tactile_recording_fuzz PRIVATE
  -fsanitize=fuzzer-no-link,${TACTILE_FUZZ_SANITIZERS} ${TACTILE_FUZZ_COMPILE_FLAGS})
tactile_warnings(tactile_recording_fuzz)
tactile_add_fuzzer(fuzz_recording_csv ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_recording_csv.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/recording)
target_link_libraries(fuzz_recording_csv PRIVATE tactile_recording_fuzz)

# XYZ/ASC clouds (libeval's text reader, in the instrumented cloud I/O above).
tactile_add_fuzzer(fuzz_xyz ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_xyz.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/xyz)
target_link_libraries(fuzz_xyz PRIVATE tactile_cloud_io_fuzz)

# OBJ (through assimp, not instrumented) and OFF (own reader) meshes: libgeom's read_mesh.
tactile_add_fuzzer(fuzz_mesh_assimp ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_mesh_assimp.cpp
                   ${CMAKE_SOURCE_DIR}/testdata/fuzz/mesh_assimp)

# libsense's ROS 1 bag readers and --salvage, instrumented (the bag sources only).
if(TACTILE_WITH_ROS)
  set(_bag_sources bag_file.cpp bag_recording.cpp bag_point_cloud.cpp bag_salvage.cpp
                   bag_structure_check.cpp stream_alignment.cpp)
  list(TRANSFORM _bag_sources PREPEND ${CMAKE_SOURCE_DIR}/libsense/src/)
  find_package(BZip2 REQUIRED)  # as libsense/CMakeLists.txt (bag_salvage.cpp)
  find_package(roslz4 REQUIRED)
  add_library(tactile_bag_fuzz STATIC EXCLUDE_FROM_ALL ${_bag_sources})
  target_include_directories(tactile_bag_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/libsense/include)
  target_include_directories(tactile_bag_fuzz SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                             ${roscpp_serialization_INCLUDE_DIRS} ${roslz4_INCLUDE_DIRS})
  target_link_libraries(tactile_bag_fuzz PUBLIC tactile_geom_fuzz ${rosbag_storage_LIBRARIES}
                        ${roscpp_serialization_LIBRARIES} BZip2::BZip2 ${roslz4_LIBRARIES})
  target_compile_options(tactile_bag_fuzz PRIVATE
    -fsanitize=fuzzer-no-link,${TACTILE_FUZZ_SANITIZERS} ${TACTILE_FUZZ_COMPILE_FLAGS})
  tactile_warnings(tactile_bag_fuzz)
  tactile_add_fuzzer(fuzz_bag ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_bag.cpp
                     ${CMAKE_SOURCE_DIR}/testdata/fuzz/bag)
  target_link_libraries(fuzz_bag PRIVATE tactile_bag_fuzz)
  list(APPEND TACTILE_FUZZERS fuzz_bag)
endif()

# The pipeline's YAML/JSON configuration (apps/tactile/pipeline/pipeline_config.cpp).
find_package(yaml-cpp QUIET)  # as apps/tactile/CMakeLists.txt
if(TARGET yaml-cpp)
  # enum_names.cpp: the option names it checks (libeval's parsers; header-only otherwise).
  add_library(tactile_pipeline_config_fuzz STATIC EXCLUDE_FROM_ALL
              ${CMAKE_SOURCE_DIR}/apps/tactile/pipeline/pipeline_config.cpp
              ${CMAKE_SOURCE_DIR}/libeval/src/enum_names.cpp)
  target_include_directories(tactile_pipeline_config_fuzz PUBLIC
                             ${CMAKE_SOURCE_DIR}/apps/tactile/pipeline
                             ${CMAKE_SOURCE_DIR}/libeval/include)
  target_link_libraries(tactile_pipeline_config_fuzz PUBLIC tactile_geom_fuzz yaml-cpp
                        nlohmann_json::nlohmann_json)
  target_compile_options(tactile_pipeline_config_fuzz PRIVATE
    -fsanitize=fuzzer-no-link,${TACTILE_FUZZ_SANITIZERS} ${TACTILE_FUZZ_COMPILE_FLAGS})
  tactile_warnings(tactile_pipeline_config_fuzz)
  tactile_add_fuzzer(fuzz_pipeline_yaml ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_pipeline_yaml.cpp
                     ${CMAKE_SOURCE_DIR}/testdata/fuzz/pipeline_yaml)
  target_link_libraries(fuzz_pipeline_yaml PRIVATE tactile_pipeline_config_fuzz)
  list(APPEND TACTILE_FUZZERS fuzz_pipeline_yaml)
endif()

# The JSON inputs: the eval manifest, a texture data set's manifest, trajectory plans and
# adjusted trajectories (fuzz_json_inputs.cpp).
if(TARGET tactile_classify)
  add_library(tactile_json_inputs_fuzz STATIC EXCLUDE_FROM_ALL
              ${CMAKE_SOURCE_DIR}/apps/tactile/eval_manifest.cpp
              ${CMAKE_SOURCE_DIR}/libclassify/src/dataset.cpp
              ${CMAKE_SOURCE_DIR}/libclassify/src/series.cpp
              ${CMAKE_SOURCE_DIR}/libsense/src/numeric_table.cpp
              ${CMAKE_SOURCE_DIR}/librl/src/trajectory_plan_file.cpp)
  target_include_directories(tactile_json_inputs_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/apps/tactile
                             ${CMAKE_SOURCE_DIR}/libclassify/include
                             ${CMAKE_SOURCE_DIR}/librl/include)
  target_link_libraries(tactile_json_inputs_fuzz PUBLIC tactile_recording_fuzz
                        nlohmann_json::nlohmann_json)
  target_compile_options(tactile_json_inputs_fuzz PRIVATE
    -fsanitize=fuzzer-no-link,${TACTILE_FUZZ_SANITIZERS} ${TACTILE_FUZZ_COMPILE_FLAGS})
  tactile_warnings(tactile_json_inputs_fuzz)
  tactile_add_fuzzer(fuzz_json_inputs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_json_inputs.cpp
                     ${CMAKE_SOURCE_DIR}/testdata/fuzz/json_inputs)
  target_link_libraries(fuzz_json_inputs PRIVATE tactile_json_inputs_fuzz)
  list(APPEND TACTILE_FUZZERS fuzz_json_inputs)
endif()

# Findings fixed (stop 22), their inputs kept in the seed corpora as regressions:
#   fuzz_mesh_assimp (regression_shifted_vertex_line.off, regression_face_index_out_of_range.off):
#     Debian's libassimp (5.2.5) aborted in its vertex joining on out-of-range face indices
#     read from a malformed OFF, and crashed (SEGV) in its OFF loader on an index out of
#     range; OFF now has its own reader (libgeom/src/off_io.cpp), and read_mesh validates
#     what assimp imports (OBJ and the rest) before its post-processing;
#   fuzz_bag (regression_connection_header_length.bag): a 2.3 GB allocation by rosbag from a
#     mutated record length; open_bag now checks the bag's record structure first
#     (libsense/src/bag_structure_check.cpp).

# `cmake --build build-fuzz --target fuzzers` builds them all (make fuzz).
add_custom_target(fuzzers DEPENDS fuzz_stl fuzz_ply fuzz_contacts_csv fuzz_cloud_ply
                  fuzz_pcd fuzz_recording_csv fuzz_xyz fuzz_mesh_assimp ${TACTILE_FUZZERS})
