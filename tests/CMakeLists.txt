find_package(GTest REQUIRED)

if(TACTILE_BUILD_TESTS)
  # One GoogleTest binary per library.
  file(GLOB TACTILE_GEOM_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/geom/*.cpp)
  if(NOT TACTILE_WITH_CAD)  # the tests of a part are built with it
    list(REMOVE_ITEM TACTILE_GEOM_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/geom/cad_export_test.cpp)
  endif()
  tactile_add_gtest(geom_tests SOURCES ${TACTILE_GEOM_TESTS} LIBS tactile::geom nlohmann_json::nlohmann_json)

  file(GLOB TACTILE_EVAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp)
  # CGAL serves as an independent reference in one test (Hausdorff); without it that test
  # skips with a message.
  find_package(CGAL QUIET)
  if(NOT CGAL_FOUND)
    list(REMOVE_ITEM TACTILE_EVAL_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/eval/cgal_hausdorff.cpp)
  endif()
  if(TACTILE_EVAL_TESTS)
    tactile_add_gtest(eval_tests SOURCES ${TACTILE_EVAL_TESTS} LIBS tactile::eval)
    if(CGAL_FOUND)
      target_link_libraries(eval_tests PRIVATE CGAL::CGAL)
      target_compile_definitions(eval_tests PRIVATE TACTILE_HAVE_CGAL=1)
    endif()
    # The FPFH, RANSAC and PCD-decoder tests call libeval's private functions.
    target_include_directories(eval_tests PRIVATE ${PROJECT_SOURCE_DIR}/libeval/src)
    target_link_libraries(eval_tests PRIVATE TBB::tbb)
    # The CloudCompare parity test reads a real Kinect depth TIFF with libsense's reader.
    target_link_libraries(eval_tests PRIVATE tactile::sense)
    target_compile_definitions(eval_tests PRIVATE TACTILE_HAVE_SENSE=1)
    # PCL's FPFH and PCD reader as independent references (fpfh_test.cpp, pcd_decoder_test.cpp).
    if(TACTILE_WITH_PCL)
      target_link_libraries(eval_tests PRIVATE ${PCL_LIBRARIES})
      target_include_directories(eval_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
      target_compile_definitions(eval_tests PRIVATE TACTILE_HAVE_PCL=1 ${PCL_DEFINITIONS})
    endif()
  endif()

  file(GLOB TACTILE_SENSE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sense/*.cpp)
  # The tests of a part are built with it.
  foreach(part_test ROS:bag_point_cloud_test ROS:bag_recording_test ROS:bag_salvage_test
                    PCL:cloud_roi_test
                    FREENECT:fakenect_test CERES:magnetometer_calibration_test)
    string(REPLACE ":" ";" pair ${part_test})
    list(GET pair 0 part)
    list(GET pair 1 file)
    if(NOT TACTILE_WITH_${part})
      list(REMOVE_ITEM TACTILE_SENSE_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/sense/${file}.cpp)
    endif()
  endforeach()
  if(TACTILE_SENSE_TESTS)
    tactile_add_gtest(sense_tests SOURCES ${TACTILE_SENSE_TESTS} LIBS tactile::sense tactile::eval)
    if(TACTILE_WITH_ROS)  # the bag tests write their own bags with rosbag::Bag
      target_include_directories(sense_tests SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                                                            ${roscpp_serialization_INCLUDE_DIRS})
      target_link_libraries(sense_tests PRIVATE ${rosbag_storage_LIBRARIES}
                                                ${roscpp_serialization_LIBRARIES})
    endif()
    # fakenect_test.cpp replays a fakenect dump through libfreenect's fakenect library.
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
  # The scripts of a part run when it is built (a core build runs the core's).
  file(GLOB TACTILE_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  set(TACTILE_CLI_NEEDS_ML pipeline report_browser rl rl_defaults rl_pressure ros_pressure
                           ros_sliding section55 section55_learning texture texture_realdata
                           trajectory)
  set(TACTILE_CLI_NEEDS_ROS kinect kinect_compare ros_pressure ros_session ros_sliding
                             salvage)
  set(TACTILE_CLI_NEEDS_PCL experiment kinect)  # Tables 5.2-5.3: the Kinect ROI
  set(TACTILE_CLI_NEEDS_FREENECT kinect)
  set(TACTILE_CLI_NEEDS_CAD reconstruct reconstruct_gpis)
  # Instrumented code runs several times slower: cli.texture took 30-38 s in Release and
  # over 120 s under `make asan-all` (ASan + UBSan, the tests two at a time).
  set(TACTILE_CLI_TIMEOUT 120)
  if(TACTILE_SANITIZE)
    set(TACTILE_CLI_TIMEOUT 480)
  endif()
  foreach(script ${TACTILE_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    set(part_missing FALSE)
    foreach(part ML ROS PCL FREENECT CAD)
      if(NOT TACTILE_WITH_${part} AND name IN_LIST TACTILE_CLI_NEEDS_${part})
        set(part_missing TRUE)
      endif()
    endforeach()
    if(part_missing)
      continue()
    endif()
    add_test(NAME cli.${name}
             COMMAND bash ${script} $<TARGET_FILE:tactile> ${CMAKE_SOURCE_DIR}/testdata)
    # COST: after the learning suites, before the unit suites (seconds each, not tens).
    # Exit code 77: the script skipped (tests/cli/lib/skip.bash), reported as "Skipped".
    set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT ${TACTILE_CLI_TIMEOUT} COST 100
                                                SKIP_RETURN_CODE 77)
    if(TACTILE_SANITIZER_TEST_ENV)
      set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "${TACTILE_SANITIZER_TEST_ENV}")
    endif()
  endforeach()
  # A live session over ROS (rosmaster, four nodes): headroom for a loaded CI machine.
  if(TEST cli.ros_session)
    set_tests_properties(cli.ros_session PROPERTIES LABELS "cli;ros" TIMEOUT 300)
  endif()
  foreach(live ros_pressure ros_sliding)
    if(TEST cli.${live})
      set_tests_properties(cli.${live} PROPERTIES LABELS "cli;ros" TIMEOUT 300)
    endif()
  endforeach()
  # Four reduced pipeline runs (about 1 min alone); headroom for a loaded CI machine.
  if(TEST cli.pipeline)
    set_tests_properties(cli.pipeline PROPERTIES TIMEOUT 300)
  endif()
  # The default `texture train` (--model auto: 38 candidates) on the four board folds of
  # real data: about 7 min of one core; first in the queue (COST) beside the unit suites.
  if(TEST cli.texture_realdata)
    set_tests_properties(cli.texture_realdata PROPERTIES LABELS "cli;realdata" TIMEOUT 1500
                                                         COST 2000)
  endif()
  # `rl train --env pressure` with its defaults, then `rl eval`: a learning test (~35 s CPU).
  if(TEST cli.rl_defaults)
    set_tests_properties(cli.rl_defaults PROPERTIES LABELS "cli;learning" TIMEOUT 600 COST 1000)
  endif()
  # A reduced Section 5.5 over 3 seeds: the adjusted test accuracy above the unadjusted one
  # by more than the seeds' spread, the barometer-only control near chance (a few minutes).
  if(TEST cli.section55_learning)
    set_tests_properties(cli.section55_learning PROPERTIES LABELS "cli;learning" TIMEOUT 1200
                                                           COST 1000)
  endif()

  # scripts/slurm/eval-array.sbatch on a single-node Slurm it starts on localhost (root,
  # Debian slurm-wlm + munge); exit 77 = skipped with the reason.
  if(TARGET tactile)
    add_test(NAME slurm.eval_array
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/eval_array.sh $<TARGET_FILE:tactile>
                     ${CMAKE_SOURCE_DIR}/testdata)
    set_tests_properties(slurm.eval_array PROPERTIES LABELS slurm SKIP_RETURN_CODE 77
                                                     TIMEOUT 600 RUN_SERIAL TRUE COST 100)
  endif()
endif()

if(TACTILE_FUZZ)
  add_subdirectory(fuzz)
endif()

if(TACTILE_BUILD_TESTS)
  # The installed package, used as a user would: a separate CMake project built against an
  # install prefix, and the Debian packages installed with dpkg into a private root.
  add_test(NAME install.consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR})
  add_test(NAME install.package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/package.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR})
  set_tests_properties(install.consumer install.package PROPERTIES
                       LABELS install TIMEOUT 600 COST 200 SKIP_RETURN_CODE 77)
  # cpack reinstalls every component: not beside the consumer's own install.
  set_tests_properties(install.package PROPERTIES RUN_SERIAL FALSE RESOURCE_LOCK install_tree)
  set_tests_properties(install.consumer PROPERTIES RESOURCE_LOCK install_tree)
endif()
