#pragma once
// Shared by the binding sources: NumPy <-> library conversions and the Mesh wrapper.
// Conversions only; every computation lives in the libraries.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tactile/eval/c2m.hpp"
#include "tactile/geom/mesh.hpp"

namespace tactile::python {

namespace py = pybind11;
using Points = std::vector<Eigen::Vector3d>;

// `obj` (any array-like) as an (N, 3) float64 C-contiguous array: NumPy copies only when
// it is not one already. Throws InputError(name, ...) for anything else, for N = 0 unless
// allow_empty, and for a non-finite value (naming its row).
py::array_t<double, py::array::c_style> points_array(py::handle obj, const char* name,
                                                     bool allow_empty = false);
// The same into the libraries' point type (one contiguous copy).
Points to_points(py::handle obj, const char* name, bool allow_empty = false);
// A 1-D float64 array of `obj` (scalars become one element), finite values only.
std::vector<double> to_doubles(py::handle obj, const char* name);

// Arrays that take ownership of the vector (no copy).
py::array_t<double> owned_array(std::vector<double>&& values);
py::array_t<double> owned_array(Points&& points);
// A read-only view of `points` kept alive by `base`.
py::array_t<double> points_view(const Points& points, py::handle base);

// True when `obj` is a tactile.geom.Mesh.
bool is_mesh(py::handle obj);

// tactile.geom.Mesh: the library mesh plus, built on first use, its C2M index (the mesh
// cannot change after construction, so the index stays valid).
class PyMesh {
 public:
  explicit PyMesh(geom::Mesh mesh) : mesh_(std::move(mesh)) {}
  const geom::Mesh& mesh() const { return mesh_; }
  // Call without the GIL: it may build the index.
  const eval::C2MReference& c2m_reference() const;

 private:
  geom::Mesh mesh_;
  mutable std::mutex mutex_;
  mutable std::unique_ptr<eval::C2MReference> c2m_;
};

void bind_geom(py::module_& m);
void bind_eval(py::module_& m);
void bind_sense(py::module_& m);

}  // namespace tactile::python
