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
           COMMAND ${name} -max_total_time=30 -rss_limit_mb=2048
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
# rest of libeval (PCL registration, heat maps) is not needed by these parsers and would
# cost minutes to compile a second time.
set(_cloud_io_sources cloud_io.cpp ply_header.cpp ply_reader.cpp ply_cloud_writer.cpp
                      pcd_header.cpp pcd_io.cpp xyz_io.cpp)
list(TRANSFORM _cloud_io_sources PREPEND ${CMAKE_SOURCE_DIR}/libeval/src/)
add_library(tactile_cloud_io_fuzz STATIC EXCLUDE_FROM_ALL ${_cloud_io_sources})
target_include_directories(tactile_cloud_io_fuzz PUBLIC ${CMAKE_SOURCE_DIR}/libeval/include
                                                        ${CMAKE_SOURCE_DIR}/libeval/src)
target_include_directories(tactile_cloud_io_fuzz SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(tactile_cloud_io_fuzz PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(tactile_cloud_io_fuzz PUBLIC tactile_geom_fuzz ${PCL_LIBRARIES})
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

# `cmake --build build-fuzz --target fuzzers` builds them all (make fuzz).
add_custom_target(fuzzers DEPENDS fuzz_stl fuzz_ply fuzz_contacts_csv fuzz_cloud_ply
                  fuzz_pcd fuzz_recording_csv)
