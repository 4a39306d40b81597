# Accuracy studies whose output is doc/results.md (run: build/bin/tactile_accuracy).
add_executable(tactile_accuracy reconstruction_accuracy.cpp)
tactile_warnings(tactile_accuracy)
target_link_libraries(tactile_accuracy PRIVATE tactile::geom)
