# Accuracy studies whose output is doc/results.md (run: build/bin/tactile_accuracy).
add_executable(tactile_accuracy reconstruction_accuracy.cpp)
tactile_warnings(tactile_accuracy)
target_link_libraries(tactile_accuracy PRIVATE tactile::geom)

# Real-data check of the texture classifier (issue 7): board pitch from fabricslide.
if(TARGET tactile_classify)
  add_executable(tactile_fabricslide_pitch fabricslide_pitch.cpp)
  tactile_warnings(tactile_fabricslide_pitch)
  target_link_libraries(tactile_fabricslide_pitch PRIVATE tactile::classify CLI11::CLI11
                                                          nlohmann_json::nlohmann_json)
  target_compile_definitions(tactile_fabricslide_pitch PRIVATE
                             TACTILE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
  # Model selection on validation on the board and 7-fabric tasks (issue 16).
  add_executable(tactile_texture_selection texture_selection.cpp)
  tactile_warnings(tactile_texture_selection)
  target_link_libraries(tactile_texture_selection PRIVATE tactile::classify CLI11::CLI11
                                                          nlohmann_json::nlohmann_json)
  target_compile_definitions(tactile_texture_selection PRIVATE
                             TACTILE_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
endif()

# GPIS against the patch methods on the same contacts (run: build/bin/tactile_gpis_study).
add_executable(tactile_gpis_study gpis_comparison.cpp)
tactile_warnings(tactile_gpis_study)
target_link_libraries(tactile_gpis_study PRIVATE tactile::geom)
