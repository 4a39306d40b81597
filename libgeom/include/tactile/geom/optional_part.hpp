#pragma once
// Optional parts of the build that are loaded on demand.
//
// Some features need heavy third-party libraries: IGES/STEP export (OpenCASCADE, "cad"),
// ROS bags ("ros"), the Kinect cloud filters (PCL, "pcl") and live Kinect capture
// (libfreenect, "freenect"). Linking them into every program would make each start-up
// map 200+ shared libraries (0.35 s for `tactile --help`). Instead each part is a shared
// module, libtactile_part_NAME.so, that the library opens with dlopen the first time one of
// its functions is called; programs that never call it never map its libraries.
//
// The module is searched for in, in order:
//   1. the folders of $TACTILE_PART_PATH (colon-separated);
//   2. DIR/../lib/tactile and DIR/../LIBDIR/tactile, DIR being the folder of the program or
//      shared object that contains this code (the build tree: build/bin -> build/lib/tactile;
//      an installed tree: PREFIX/bin -> PREFIX/LIBDIR/tactile);
//   3. the install folder chosen at configure time (CMAKE_INSTALL_FULL_LIBDIR/tactile).
// A part switched off at configure time (TACTILE_WITH_CAD=OFF, ...) is reported as such.
#include <string>

namespace tactile::geom {

// The entry table of part `name`, exported by its module as the C symbol
// `tactile_part_<name>_v1` (a function returning a pointer to a table of function
// pointers, private to the library that defines the part). Loaded once per process;
// thread-safe. Throws InputError(what, "... is not in this build (TACTILE_WITH_X=OFF)")
// or InputError(what, "... module not found / not loadable: <dlerror>").
const void* load_part(const std::string& name, const std::string& what);

// True when part `name` can be loaded (tries to load it).
bool part_available(const std::string& name);

// Typed access: `load_part<CadPartApi>("cad", path)`.
template <class Api>
const Api& load_part(const std::string& name, const std::string& what) {
  return *static_cast<const Api*>(load_part(name, what));
}

}  // namespace tactile::geom
