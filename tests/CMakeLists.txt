find_package(GTest REQUIRED)

if(TACTILE_BUILD_TESTS)
  # One GoogleTest binary per library.
  file(GLOB TACTILE_GEOM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/geom/*.cpp)
  tactile_add_gtest(geom_tests SOURCES ${TACTILE_GEOM_TESTS} LIBS tactile::geom)

  file(GLOB TACTILE_EVAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp)
  if(TACTILE_EVAL_TESTS)
    tactile_add_gtest(eval_tests SOURCES ${TACTILE_EVAL_TESTS} LIBS tactile::eval)
    # Test helpers may use the libraries libeval hides (OpenCV to read images back, CGAL
    # (tests/eval/cgal_hausdorff.cpp cross-checks the Hausdorff distances)
    # and PCL as independent references).
    target_link_libraries(eval_tests PRIVATE ${OpenCV_LIBS} ${PCL_LIBRARIES} CGAL::CGAL)  # CGAL: cgal_hausdorff.cpp
    target_include_directories(eval_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
    # The FPFH, RANSAC and PCD-decoder tests call libeval's private functions.
    target_include_directories(eval_tests PRIVATE ${PROJECT_SOURCE_DIR}/libeval/src)
    target_link_libraries(eval_tests PRIVATE TBB::tbb)
    # PCL's FPFH and PCD reader as independent references (fpfh_test.cpp, pcd_decoder_test.cpp).
    if(PCL_FOUND)
      target_compile_definitions(eval_tests PRIVATE TACTILE_HAVE_PCL=1 ${PCL_DEFINITIONS})
    endif()
  endif()

  file(GLOB TACTILE_SENSE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sense/*.cpp)
  if(TACTILE_SENSE_TESTS)
    tactile_add_gtest(sense_tests SOURCES ${TACTILE_SENSE_TESTS} LIBS tactile::sense)
    # The bag tests write their own bags with rosbag::Bag.
    target_include_directories(sense_tests SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                                                          ${roscpp_serialization_INCLUDE_DIRS})
    target_link_libraries(sense_tests PRIVATE ${rosbag_storage_LIBRARIES}
                                              ${roscpp_serialization_LIBRARIES})
    # Kinect tests read the reference PCD with libeval's reader, and replay a fakenect
    # dump through libfreenect's fakenect library (tests/sense/fakenect_test.cpp).
    target_link_libraries(sense_tests PRIVATE tactile::eval)
    find_path(TACTILE_FAKENECT_DIR libfreenect.so.0.5
              PATHS /usr/lib/x86_64-linux-gnu/fakenect /usr/lib/fakenect NO_DEFAULT_PATH)
    if(TACTILE_FAKENECT_DIR)
      target_compile_definitions(sense_tests PRIVATE TACTILE_FAKENECT_DIR="${TACTILE_FAKENECT_DIR}")
    endif()
  endif()

  file(GLOB TACTILE_RL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rl/*.cpp)
  if(TACTILE_RL_TESTS AND TARGET tactile_rl)
    tactile_add_gtest(rl_tests SOURCES ${TACTILE_RL_TESTS} LIBS tactile::rl)
  endif()
  # PPO must learn a toy task: slower (seconds), so a label of its own.
  file(GLOB TACTILE_RL_LEARNING_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rl/learning/*.cpp)
  if(TACTILE_RL_LEARNING_TESTS AND TARGET tactile_rl)
    tactile_add_gtest(rl_learning_tests SOURCES ${TACTILE_RL_LEARNING_TESTS} LIBS tactile::rl
                      LABEL learning)
  endif()

  file(GLOB TACTILE_CLASSIFY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/classify/*.cpp)
  if(TACTILE_CLASSIFY_TESTS AND TARGET tactile_classify)
    tactile_add_gtest(classify_tests SOURCES ${TACTILE_CLASSIFY_TESTS} LIBS tactile::classify)
  endif()

  # SISL (AGPL, static) is linked into this one test executable only, never into the
  # toolkit. Without libsisl-dev the test is replaced by one that skips with a message.
  find_library(SISL_LIBRARY NAMES libsisl.a sisl)
  find_path(SISL_INCLUDE_DIR sisl.h)
  if(SISL_LIBRARY AND SISL_INCLUDE_DIR)
    tactile_add_gtest(geom_sisl_oracle_tests SOURCES geom/sisl/nurbs_vs_sisl_test.cpp
                      LIBS tactile::geom ${SISL_LIBRARY} m LABEL oracle)
    target_include_directories(geom_sisl_oracle_tests SYSTEM PRIVATE ${SISL_INCLUDE_DIR})
    target_compile_definitions(geom_sisl_oracle_tests PRIVATE TACTILE_HAVE_SISL=1)
  else()
    message(STATUS "SISL not found: the NURBS oracle test will skip")
    tactile_add_gtest(geom_sisl_oracle_tests SOURCES geom/sisl/nurbs_vs_sisl_test.cpp
                      LIBS tactile::geom LABEL oracle)
  endif()

  # End-to-end tests of the `tactile` command (shell scripts, one ctest each).
  file(GLOB TACTILE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(script ${TACTILE_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name}
             COMMAND bash ${script} $<TARGET_FILE:tactile> ${CMAKE_SOURCE_DIR}/testdata)
    # COST: after the learning suites, before the unit suites (seconds each, not tens).
    set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 120 COST 100)
  endforeach()
  # Four reduced pipeline runs (about 1 min alone); headroom for a loaded CI machine.
  set_tests_properties(cli.pipeline PROPERTIES TIMEOUT 300)
endif()

if(TACTILE_FUZZ)
  add_subdirectory(fuzz)
endif()
