# libclassify: tactile time series, texture data sets and their classifiers. Depends on
# libsense (recordings). LibTorch stays inside src/*.cpp (public headers: Eigen,
# the standard library and libsense types); only src/classifier.cpp includes torch.
file(GLOB TACTILE_CLASSIFY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_classify ${TACTILE_CLASSIFY_SOURCES})
add_library(tactile::classify ALIAS tactile_classify)
set_target_properties(tactile_classify PROPERTIES EXPORT_NAME classify POSITION_INDEPENDENT_CODE ON)
target_include_directories(tactile_classify PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
tactile_warnings(tactile_classify)
target_link_libraries(tactile_classify
  PUBLIC tactile::sense
  PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(tactile_classify SYSTEM PRIVATE ${TORCH_INCLUDE_DIRS})
