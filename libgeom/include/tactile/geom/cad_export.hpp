#pragma once
// NURBS patches to CAD files (IGES, STEP) and back, through OpenCASCADE. Units: mm.
// Each NurbsSurface becomes one OpenCASCADE Geom_BSplineSurface with the same degrees,
// knots (as distinct values and multiplicities), control points and weights, untrimmed
// (its face is bounded by the full parameter rectangle). See doc/formats.md, sections
// "IGES" and "STEP".
//
// OpenCASCADE's translators keep settings in process-wide state (Interface_Static): do not
// call these functions from several threads at once.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactile/geom/nurbs_surface.hpp"

namespace tactile::geom {

// Writes `patches` as an IGES 5.3 file in mm: one face per patch ("Faces" mode), i.e. an
// entity 144 (trimmed surface) whose base surface is an entity 128 (rational B-spline
// surface), bounded by its parameter rectangle (no boundary curves needed). Reals are
// printed with 17 significant digits, so knots, points and weights read back bit for bit.
// Through write_file_atomically: no partial file on failure. OpenCASCADE's console
// messages are suppressed while it runs.
// Throws InputError(path, reason) when `patches` is empty, a coordinate, weight or knot is
// neither 0 nor of magnitude 1e-99 to 1e99 (OpenCASCADE's number buffer is too short for
// the others), or OpenCASCADE rejects a patch (reason "patch K rejected by OpenCASCADE:
// ...", e.g. for an interior knot of multiplicity degree + 1); Error(path, reason) when the
// file cannot be written.
void write_iges(const std::string& path, const std::vector<NurbsSurface>& patches);

// Writes `patches` as a STEP AP214 file in mm: the faces, one per patch, collected in one
// compound and written as a SHELL_BASED_SURFACE_MODEL of B_SPLINE_SURFACE_WITH_KNOTS
// (rational where the weights differ). Same precision, atomicity, silence and errors as
// write_iges.
void write_step(const std::string& path, const std::vector<NurbsSurface>& patches);

// Reads an IGES (.igs, .iges) or STEP (.stp, .step) file, by extension, and returns the
// B-spline surfaces of its faces in file order, in mm, converted to NurbsSurface: flat
// knot vectors (each distinct knot repeated by its multiplicity), points u-major, weights
// 1 where the surface is not rational; a periodic surface is first made non-periodic.
// Faces on other surface types (planes, cylinders, ...) are skipped.
// Throws InputError(path, reason) when the file is missing, has another extension, cannot
// be parsed, or holds no B-spline surface.
std::vector<NurbsSurface> read_cad_surfaces(const std::string& path);

// Cross-check for tests: evaluates `patch` at each (u, v) with OpenCASCADE's own
// Geom_BSplineSurface::D0, after the same conversion the writers use. Points in mm.
// Throws InputError("NURBS patch", reason) when OpenCASCADE rejects the patch.
std::vector<Eigen::Vector3d> evaluate_with_opencascade(const NurbsSurface& patch,
                                                       const std::vector<Eigen::Vector2d>& uv);

}  // namespace tactile::geom
