// The compiled part of the `tactile` package: tactile._tactile with submodules geom, eval
// and sense (tactile/__init__.py re-exports them), plus InputError and read_cloud.
#include <cmath>
#include <cstring>
#include <sstream>

#include "common.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::python {

py::array_t<double, py::array::c_style> points_array(py::handle obj, const char* name,
                                                     bool allow_empty) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array array = Array::ensure(obj);
  if (!array) {
    PyErr_Clear();
    throw InputError(name, "expected an (N, 3) array of numbers");
  }
  if (array.ndim() != 2 || array.shape(1) != 3) {
    std::ostringstream reason;
    reason << "expected an array of shape (N, 3), got shape (";
    for (py::ssize_t k = 0; k < array.ndim(); ++k) reason << (k ? ", " : "") << array.shape(k);
    reason << (array.ndim() == 1 ? ",)" : ")");
    throw InputError(name, reason.str());
  }
  if (array.shape(0) == 0 && !allow_empty) throw InputError(name, "no points (an empty array)");
  const double* data = array.data();
  const py::ssize_t n = array.shape(0);
  py::gil_scoped_release release;  // `array` keeps the buffer alive
  for (py::ssize_t i = 0; i < n; ++i) {
    if (!std::isfinite(data[3 * i]) || !std::isfinite(data[3 * i + 1]) ||
        !std::isfinite(data[3 * i + 2])) {
      throw InputError(name, "row " + std::to_string(i) + " has a non-finite coordinate");
    }
  }
  return array;
}

Points to_points(py::handle obj, const char* name, bool allow_empty) {
  const auto array = points_array(obj, name, allow_empty);
  Points points(static_cast<std::size_t>(array.shape(0)));
  static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d is three doubles");
  py::gil_scoped_release release;
  if (!points.empty()) std::memcpy(points.data()->data(), array.data(), points.size() * 24);
  return points;
}

std::vector<double> to_doubles(py::handle obj, const char* name) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array array = Array::ensure(obj);
  if (!array) {
    PyErr_Clear();
    throw InputError(name, "expected numbers");
  }
  std::vector<double> values(array.data(), array.data() + array.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]))
      throw InputError(name, "value " + std::to_string(i) + " is not finite");
  }
  return values;
}

namespace {

template <class Vector>
py::capsule owner_of(Vector* vector) {
  return py::capsule(vector, [](void* p) { delete static_cast<Vector*>(p); });
}

void make_read_only(py::array& array) {
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
}

}  // namespace

py::array_t<double> owned_array(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  return py::array_t<double>({static_cast<py::ssize_t>(owned->size())}, owned->data(),
                             owner_of(owned));
}

py::array_t<double> owned_array(Points&& points) {
  auto* owned = new Points(std::move(points));
  const py::ssize_t n = static_cast<py::ssize_t>(owned->size());
  return py::array_t<double>({n, py::ssize_t{3}}, owned->empty() ? nullptr : owned->data()->data(),
                             owner_of(owned));
}

py::array_t<double> points_view(const Points& points, py::handle base) {
  const py::ssize_t n = static_cast<py::ssize_t>(points.size());
  py::array_t<double> view({n, py::ssize_t{3}}, points.empty() ? nullptr : points.data()->data(),
                           base);
  make_read_only(view);
  return view;
}

bool is_mesh(py::handle obj) { return py::isinstance<PyMesh>(obj); }

const eval::C2MReference& PyMesh::c2m_reference() const {
  std::lock_guard<std::mutex> lock(mutex_);
  // Pseudo-normals are built by the first robust-sign query (C2MReference::prepare).
  if (!c2m_) c2m_ = std::make_unique<eval::C2MReference>(mesh_, false);
  return *c2m_;
}

}  // namespace tactile::python

using namespace tactile;
using namespace tactile::python;

PYBIND11_MODULE(_tactile, m) {
  // Each docstring starts with its own signature line, in Python terms.
  py::options docstring_options;
  docstring_options.disable_function_signatures();
  m.doc() =
      "tactile: surface reconstruction from tactile contacts and its metrology.\n\n"
      "Units: mm for lengths, s for time, rad for angles. Point arrays are float64 (N, 3);\n"
      "any array-like is accepted and copied only when it is not C-contiguous float64.\n"
      "Bad input raises tactile.InputError (a ValueError) naming the argument or file.";

  // Exception types live as long as the process (no static py::object to destroy after
  // the interpreter has gone).
  static PyObject* const error = PyErr_NewExceptionWithDoc(
      "tactile.Error", "A failure inside the toolkit that is not the input's fault.",
      PyExc_RuntimeError, nullptr);
  static PyObject* const input_error = PyErr_NewExceptionWithDoc(
      "tactile.InputError",
      "Bad input: a wrong array shape, a NaN, an unreadable or malformed file, an option\n"
      "out of range. A ValueError; the message is the C++ library's 'where: reason', where\n"
      "names the argument (e.g. 'points') or the file.",
      PyExc_ValueError, nullptr);
  m.add_object("Error", py::handle(error));
  m.add_object("InputError", py::handle(input_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(error, e.what());
    }
  });

  py::module_ geom = m.def_submodule("geom", "Meshes, mesh files and surface reconstruction.");
  py::module_ eval = m.def_submodule("eval", "Metrology: C2M, C2C, Hausdorff, ICP, evaluation.");
  py::module_ sense = m.def_submodule("sense", "Sensing: orientation filters.");
  bind_geom(geom);
  bind_eval(eval);
  bind_sense(sense);

  m.def(
      "read_cloud",
      [](const std::string& path, double scale, bool drop_non_finite) {
        eval::CloudReadOptions options;
        options.scale = scale;
        options.drop_non_finite = drop_non_finite;
        geom::PointCloud cloud;
        {
          py::gil_scoped_release release;
          cloud = eval::read_cloud(path, options);
        }
        py::dict scalars;
        for (auto& [name, values] : cloud.scalars)
          scalars[py::str(name)] = owned_array(std::move(values));
        return py::make_tuple(owned_array(std::move(cloud.points)), scalars);
      },
      py::arg("path"), py::arg("scale") = 1.0, py::arg("drop_non_finite") = false,
      "read_cloud(path, scale=1.0, drop_non_finite=False) -> (points, scalars)\n\n"
      "Reads a point cloud (.ply, .pcd, .xyz/.asc/.txt/.pts; doc/cloud_formats.md).\n"
      "points: (N, 3) float64, mm after multiplying by `scale` (1000 for metres).\n"
      "scalars: dict name -> (N,) float64, the file's scalar fields (may hold NaN).\n"
      "Raises InputError for a missing or malformed file, or a non-finite point unless\n"
      "drop_non_finite removes such points.");
}
