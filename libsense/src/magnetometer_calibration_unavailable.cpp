// The magnetometer fit of a build without Ceres (TACTILE_WITH_CERES=OFF): the algebraic
// start (magnetometer_ellipsoid.cpp) stays available; the least-squares refinement says
// that its part is off.
#include "tactile/geom/error.hpp"
#include "tactile/sense/magnetometer_calibration.hpp"

namespace tactile::sense {
namespace {
[[noreturn]] void unavailable() {
  throw InputError("magnetometer calibration",
                   "the Ceres refinement is not in this build (configure with "
                   "-DTACTILE_WITH_CERES=ON); fit_ellipsoid_algebraic is");
}
}  // namespace

MagnetometerFitReport fit_magnetometer_calibration(const std::vector<Eigen::Vector3d>&,
                                                   const MagnetometerFitOptions&,
                                                   const std::string&) {
  unavailable();
}

MagnetometerFitReport fit_magnetometer_calibration(const Recording&, const MagnetometerFitOptions&,
                                                   const std::string&) {
  unavailable();
}

}  // namespace tactile::sense
