# Numbered examples: examples/NN_name.cpp -> executable example_NN_name, run by ctest as
# example.NN_name (label "example") through examples/checks/NN_name.sh, which checks its
# output on testdata/ (and, where a command does the same, against `tactile`):
#   bash checks/NN_name.sh EXAMPLE_BINARY TACTILE_BINARY|none TESTDATA_DIR
# A check exits 77 (ctest: skipped) with a message when something it needs is absent.
set(TACTILE_EXAMPLE_CLI none)
if(TARGET tactile)
  set(TACTILE_EXAMPLE_CLI $<TARGET_FILE:tactile>)
endif()

function(tactile_add_example name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(example_${name} ${name}.cpp)
  tactile_warnings(example_${name})
  target_link_libraries(example_${name} PRIVATE ${ARG_LIBS})
  tactile_uses_parts(example_${name})
  add_test(NAME example.${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/checks/${name}.sh
                   $<TARGET_FILE:example_${name}> ${TACTILE_EXAMPLE_CLI}
                   ${PROJECT_SOURCE_DIR}/testdata)
  set_tests_properties(example.${name} PROPERTIES LABELS example TIMEOUT 180 COST 100
                                                  SKIP_RETURN_CODE 77)
endfunction()

tactile_add_example(01_evaluate_reconstruction LIBS tactile::eval)
tactile_add_example(07_evaluate_in_chunks LIBS tactile::eval)
if(TACTILE_WITH_CAD)  # writes STEP: the CAD part
  tactile_add_example(02_contacts_to_cad LIBS tactile::geom)
endif()
tactile_add_example(03_orientation LIBS tactile::sense)
tactile_add_example(09_next_best_touch LIBS tactile::sense)
if(TARGET tactile::sense)
  tactile_add_example(04_kinect_vs_mesh LIBS tactile::sense tactile::eval)
endif()
if(TARGET tactile::rl)
  tactile_add_example(05_pressure_policy LIBS tactile::rl)
endif()
if(TARGET tactile::classify)
  tactile_add_example(06_texture_classify LIBS tactile::classify)
  tactile_add_example(08_texture_stream LIBS tactile::classify)
  tactile_add_example(10_texture_model_selection LIBS tactile::classify)
endif()

# doc/examples.md quotes each example as it is.
add_test(NAME example.doc_quotes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/checks/doc_quotes.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(example.doc_quotes PROPERTIES LABELS example)
