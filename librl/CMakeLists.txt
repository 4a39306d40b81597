# librl: environments (Gymnasium semantics) and PPO. Depends on libsense and libgeom.
# LibTorch stays inside the few src/*.cpp that need it (ppo.cpp, ppo_math.cpp,
# policy_io.cpp): public headers expose Eigen and the standard library only, so that
# users of tactile::rl neither compile nor see LibTorch's headers.
file(GLOB TACTILE_RL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(tactile_rl ${TACTILE_RL_SOURCES})
add_library(tactile::rl ALIAS tactile_rl)
set_target_properties(tactile_rl PROPERTIES EXPORT_NAME rl POSITION_INDEPENDENT_CODE ON)
target_include_directories(tactile_rl PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
tactile_warnings(tactile_rl)
target_link_libraries(tactile_rl PUBLIC tactile::sense tactile::geom
                                 PRIVATE ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json)
