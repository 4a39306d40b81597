// tactile.geom: Mesh, mesh files, reconstruction from contacts.
#include <cmath>
#include <cstring>
#include <optional>

#include "common.hpp"
#include "tactile/geom/cad_export.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/patch_grid_point.hpp"
#include "tactile/geom/stl_io.hpp"
#include "tactile/geom/tessellate.hpp"

namespace tactile::python {
namespace {

std::vector<Eigen::Vector3i> to_triangles(py::handle obj, std::size_t vertex_count) {
  using Array = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;
  Array array = Array::ensure(obj);
  if (!array) {
    PyErr_Clear();
    throw InputError("triangles", "expected an (M, 3) array of vertex indices");
  }
  if (array.ndim() != 2 || array.shape(1) != 3)
    throw InputError("triangles", "expected an array of shape (M, 3)");
  if (array.shape(0) == 0) throw InputError("triangles", "no triangles (an empty array)");
  std::vector<Eigen::Vector3i> triangles(static_cast<std::size_t>(array.shape(0)));
  std::memcpy(triangles.data()->data(), array.data(), triangles.size() * 3 * sizeof(int));
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (triangles[t][k] < 0 || static_cast<std::size_t>(triangles[t][k]) >= vertex_count) {
        throw InputError("triangles", "row " + std::to_string(t) + " has vertex index " +
                                          std::to_string(triangles[t][k]) + ", not in [0, " +
                                          std::to_string(vertex_count) + ")");
      }
    }
  }
  return triangles;
}

// A contacts table: a structured array or a dict of columns (row, col, x, y, z, nx, ny, nz;
// optional qw, qx, qy, qz and flags), or the path of a contacts CSV.
geom::ContactGrid to_contact_grid(py::handle contacts) {
  if (py::isinstance<py::str>(contacts)) {
    const std::string path = contacts.cast<std::string>();
    py::gil_scoped_release release;
    return geom::read_contacts_csv(path);
  }
  auto column = [&](const char* name) -> std::optional<std::vector<double>> {
    py::object values;
    try {
      values = contacts[py::str(name)];
    } catch (const py::error_already_set&) {
      return std::nullopt;
    }
    return to_doubles(values, name);
  };
  const char* required[] = {"row", "col", "x", "y", "z", "nx", "ny", "nz"};
  std::vector<std::vector<double>> columns;
  for (const char* name : required) {
    auto values = column(name);
    if (!values)
      throw InputError(
          "contacts", std::string("no '") + name + "' column (need row, col, x, y, z, nx, ny, nz)");
    if (!columns.empty() && values->size() != columns[0].size())
      throw InputError(name, "has " + std::to_string(values->size()) + " values, 'row' has " +
                                 std::to_string(columns[0].size()));
    columns.push_back(std::move(*values));
  }
  std::vector<std::vector<double>> quaternion;
  for (const char* name : {"qw", "qx", "qy", "qz"}) {
    if (auto values = column(name)) quaternion.push_back(std::move(*values));
  }
  if (!quaternion.empty() && quaternion.size() != 4)
    throw InputError("contacts", "give all four of qw, qx, qy, qz or none");
  const auto flags = column("flags");
  const std::size_t n = columns[0].size();
  for (const auto& q : quaternion)
    if (q.size() != n) throw InputError("contacts", "the quaternion columns' lengths differ");
  if (flags && flags->size() != n) throw InputError("flags", "length differs from 'row'");

  std::vector<geom::Contact> list(n);
  for (std::size_t i = 0; i < n; ++i) {
    geom::Contact& c = list[i];
    const double row = columns[0][i], col = columns[1][i];
    if (row < 0 || col < 0 || row != std::floor(row) || col != std::floor(col) || row > 1e9 ||
        col > 1e9)
      throw InputError("contacts", "contact " + std::to_string(i) +
                                       ": row and col must be non-negative integers");
    c.row = static_cast<int>(row);
    c.col = static_cast<int>(col);
    c.position = {columns[2][i], columns[3][i], columns[4][i]};
    const Eigen::Vector3d normal(columns[5][i], columns[6][i], columns[7][i]);
    if (!(normal.norm() > 0.0))
      throw InputError("contacts", "contact " + std::to_string(i) + ": zero normal");
    // The CSV reader's rule: unit normals bit for bit, others normalised.
    c.normal = std::abs(normal.squaredNorm() - 1.0) < 1e-14 ? normal : normal.normalized();
    if (!quaternion.empty()) {
      c.orientation =
          Eigen::Quaterniond(quaternion[0][i], quaternion[1][i], quaternion[2][i], quaternion[3][i])
              .normalized();
    }
    if (flags) c.flags = static_cast<std::uint32_t>((*flags)[i]);
  }
  return geom::assemble_contact_grid(std::move(list), "contacts");
}

// The surface of geom.reconstruct: the patches and, made on first use, their mesh.
struct Reconstruction {
  geom::PatchGrid patches;
  geom::TessellationOptions tessellation;
  std::optional<std::shared_ptr<PyMesh>> mesh;

  std::shared_ptr<PyMesh> get_mesh() {
    if (!mesh) {
      geom::Mesh m;
      {
        py::gil_scoped_release release;
        m = geom::tessellate(patches, tessellation);
      }
      mesh = std::make_shared<PyMesh>(std::move(m));
    }
    return *mesh;
  }
};

}  // namespace

void bind_geom(py::module_& m) {
  py::class_<PyMesh, std::shared_ptr<PyMesh>>(
      m, "Mesh",
      "Mesh(vertices, triangles, normals=None)\n\n"
      "A triangle mesh in mm. vertices: (N, 3) float64; triangles: (M, 3) vertex indices\n"
      "(0-based, counter-clockwise seen from the side the normal points to); normals:\n"
      "optional (N, 3) per-vertex normals. The mesh is immutable: .vertices, .triangles and\n"
      ".normals are read-only NumPy views of its storage (no copy). Raises InputError\n"
      "naming the argument for a wrong shape, a NaN or an index out of range.")
      .def(py::init([](py::handle vertices, py::handle triangles, py::handle normals) {
             geom::Mesh mesh;
             mesh.vertices = to_points(vertices, "vertices");
             mesh.triangles = to_triangles(triangles, mesh.vertices.size());
             if (!normals.is_none()) {
               mesh.normals = to_points(normals, "normals");
               if (mesh.normals.size() != mesh.vertices.size())
                 throw InputError("normals", "expected one per vertex");
             }
             return std::make_shared<PyMesh>(std::move(mesh));
           }),
           py::arg("vertices"), py::arg("triangles"), py::arg("normals") = py::none())
      .def_property_readonly(
          "vertices",
          [](py::object self) { return points_view(self.cast<PyMesh&>().mesh().vertices, self); },
          "(N, 3) float64 vertex positions, mm (read-only view).")
      .def_property_readonly(
          "triangles",
          [](py::object self) {
            const auto& t = self.cast<PyMesh&>().mesh().triangles;
            py::array_t<std::int32_t> view({static_cast<py::ssize_t>(t.size()), py::ssize_t{3}},
                                           t.data()->data(), self);
            py::detail::array_proxy(view.ptr())->flags &=
                ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
            return view;
          },
          "(M, 3) int32 vertex indices (read-only view).")
      .def_property_readonly(
          "normals",
          [](py::object self) -> py::object {
            const auto& n = self.cast<PyMesh&>().mesh().normals;
            if (n.empty()) return py::none();
            return points_view(n, self);
          },
          "(N, 3) float64 per-vertex unit normals, or None.")
      .def_property_readonly("vertex_count",
                             [](const PyMesh& p) { return p.mesh().vertex_count(); })
      .def_property_readonly("triangle_count",
                             [](const PyMesh& p) { return p.mesh().triangle_count(); })
      .def(
          "area", [](const PyMesh& p) { return geom::surface_area(p.mesh()); },
          "Sum of the triangle areas, mm^2.")
      .def("__repr__", [](const PyMesh& p) {
        return "<tactile.geom.Mesh " + std::to_string(p.mesh().vertex_count()) + " vertices, " +
               std::to_string(p.mesh().triangle_count()) + " triangles>";
      });

  m.def(
      "read_mesh",
      [](const std::string& path) {
        geom::Mesh mesh;
        {
          py::gil_scoped_release release;
          mesh = geom::read_mesh(path);
        }
        return std::make_shared<PyMesh>(std::move(mesh));
      },
      py::arg("path"),
      "read_mesh(path) -> Mesh\n\n"
      "Reads .stl (float precision), .ply (exact), .obj/.off (assimp, float) in mm\n"
      "(doc/formats.md). Raises InputError(path: reason) for a missing or malformed file.");
  m.def(
      "write_mesh",
      [](const std::string& path, const PyMesh& mesh) {
        py::gil_scoped_release release;
        geom::write_mesh(path, mesh.mesh());
      },
      py::arg("path"), py::arg("mesh"),
      "write_mesh(path, mesh)\n\n"
      "Writes .stl (binary, float), .ply (binary, double: exact) or .obj (%.17g: exact) by\n"
      "extension, atomically (no partial file on failure).");

  py::class_<Reconstruction, std::shared_ptr<Reconstruction>>(
      m, "Reconstruction",
      "The NURBS surface through a contact grid (from geom.reconstruct): one patch per grid\n"
      "cell. Parameters (u, v) in [0, 1]^2 cover the whole surface, u along the contact\n"
      "rows, v along the columns, each cell an equal share.")
      .def("mesh", &Reconstruction::get_mesh,
           "The tessellated surface (samples per patch side as given to reconstruct).")
      .def(
          "write_stl",
          [](Reconstruction& r, const std::string& path) {
            auto mesh = r.get_mesh();
            py::gil_scoped_release release;
            geom::write_stl(path, mesh->mesh());
          },
          py::arg("path"), "Writes the tessellated surface as binary STL (mm), atomically.")
      .def(
          "write_step",
          [](const Reconstruction& r, const std::string& path) {
            py::gil_scoped_release release;
            geom::write_step(path, r.patches.patches());
          },
          py::arg("path"), "Writes the patches as STEP AP214 B-spline surfaces (mm).")
      .def(
          "write_iges",
          [](const Reconstruction& r, const std::string& path) {
            py::gil_scoped_release release;
            geom::write_iges(path, r.patches.patches());
          },
          py::arg("path"), "Writes the patches as IGES 5.3 (entity 128) surfaces (mm).")
      .def(
          "evaluate",
          [](const Reconstruction& r, py::handle u, py::handle v) -> py::object {
            const std::vector<double> us = to_doubles(u, "u");
            const std::vector<double> vs = to_doubles(v, "v");
            if (us.size() != vs.size() && us.size() != 1 && vs.size() != 1)
              throw InputError("v", "has " + std::to_string(vs.size()) + " values, u has " +
                                        std::to_string(us.size()));
            const std::size_t n = std::max(us.size(), vs.size());
            Points points(n);
            {
              py::gil_scoped_release release;
              for (std::size_t i = 0; i < n; ++i) {
                points[i] = geom::grid_point(r.patches, us[us.size() == 1 ? 0 : i],
                                             vs[vs.size() == 1 ? 0 : i]);
              }
            }
            py::array_t<double> out = owned_array(std::move(points));
            const bool scalar = py::isinstance<py::float_>(u) || py::isinstance<py::int_>(u);
            if (scalar && (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)))
              return out.attr("reshape")(3);
            return std::move(out);
          },
          py::arg("u"), py::arg("v"),
          "evaluate(u, v) -> (N, 3) points in mm ((3,) for two scalars)\n\n"
          "u, v: numbers or 1-D arrays of equal length (a scalar pairs with every value of\n"
          "the other), each in [0, 1]. Raises InputError outside [0, 1].")
      .def_property_readonly(
          "rows", [](const Reconstruction& r) { return r.patches.rows(); },
          "Patch rows (contact rows - 1).")
      .def_property_readonly("cols", [](const Reconstruction& r) { return r.patches.cols(); })
      .def_property_readonly(
          "method", [](const Reconstruction& r) { return geom::to_string(r.patches.method()); });

  m.def(
      "reconstruct",
      [](py::handle contacts, const std::string& method, int samples, bool solid) {
        const geom::ContactGrid grid = to_contact_grid(contacts);
        geom::PatchGridOptions options;
        options.method = geom::parse_patch_method(method);
        if (samples < 2) throw InputError("samples", "must be at least 2");
        std::shared_ptr<Reconstruction> r;
        {
          py::gil_scoped_release release;
          r = std::make_shared<Reconstruction>(
              Reconstruction{geom::PatchGrid(grid, options), {}, std::nullopt});
        }
        r->tessellation.samples_per_side = samples;
        r->tessellation.solid = solid;
        return r;
      },
      py::arg("contacts"), py::arg("method") = "hermite", py::arg("samples") = 16,
      py::arg("solid") = false,
      "reconstruct(contacts, method='hermite', samples=16, solid=False) -> Reconstruction\n\n"
      "The surface through an m x n contact grid, as `tactile reconstruct` makes it.\n"
      "contacts: a NumPy structured array or a dict of equal-length columns row, col (grid\n"
      "index), x, y, z (mm), nx, ny, nz (outward normal, any non-zero length), optional\n"
      "qw, qx, qy, qz and flags; or the path of a contacts CSV. Every (row, col) of the\n"
      "grid must appear once. method: 'hermite' (C1 bicubic, default), 'thesis' or\n"
      "'coons' (doc/reconstruction.md). samples: samples per patch side of .mesh().\n"
      "solid: close the mesh into a solid (walls and a base).");
}

}  // namespace tactile::python
