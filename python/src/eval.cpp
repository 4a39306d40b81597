// tactile.eval: C2M, C2C, Hausdorff, ICP and the whole evaluation.
#include <cmath>
#include <limits>
#include <set>

#include "common.hpp"
#include "tactile/eval/c2c.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/hausdorff.hpp"
#include "tactile/eval/icp.hpp"
#include "tactile/eval/mesh_sampling.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::python {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void check_threads(int threads) {
  if (threads < 0) throw InputError("threads", "must be >= 0 (0: all cores)");
}

// Points of a Mesh argument's surface (area-uniform, seeded), or the array itself.
Points points_or_samples(py::handle obj, const char* name, std::size_t samples,
                         std::uint64_t seed) {
  if (!is_mesh(obj)) return to_points(obj, name);
  const PyMesh& mesh = obj.cast<const PyMesh&>();
  eval::SamplingOptions options;
  options.count = samples;
  options.seed = seed;
  options.normals = false;
  py::gil_scoped_release release;
  return eval::sample_mesh(mesh.mesh(), options).points;
}

py::dict hausdorff_dict(const eval::HausdorffResult& h) {
  py::dict d;
  d["a_to_b"] = h.cmp_to_ref;
  d["b_to_a"] = h.ref_to_cmp;
  d["symmetric"] = h.symmetric;
  d["mean_a_to_b"] = h.mean_cmp_to_ref;
  d["rms_a_to_b"] = h.rms_cmp_to_ref;
  return d;
}

struct Evaluation {
  eval::EvaluationResult result;
};

py::array_t<bool> bool_array(const std::vector<std::uint8_t>& flags) {
  py::array_t<bool> out(static_cast<py::ssize_t>(flags.size()));
  bool* data = out.mutable_data();
  for (std::size_t i = 0; i < flags.size(); ++i) data[i] = flags[i] != 0;
  return out;
}

py::array_t<double> values_view(const std::vector<double>& values, py::handle base) {
  py::array_t<double> view({static_cast<py::ssize_t>(values.size())}, values.data(), base);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

const char* const kC2MDoc = R"(c2m(points, mesh, sign="robust", threads=0) -> (N,) float64

Cloud-to-mesh distances: for each point, the exact (double precision) distance in mm to
the closest point on the mesh's triangles, with a sign.

points: (N, 3) float64 array-like, mm. mesh: tactile.geom.Mesh, mm.
Returns the signed distances d_i, |d_i| the unsigned distance.

Sign convention: d_i > 0 when the point lies on the side the mesh's normals point to
(the normals follow the triangles' counter-clockwise winding, right-hand rule), d_i < 0
behind the surface; 0 on it.
  sign="robust" (default): sign of (p - closest) . N, N the angle-weighted pseudo-normal
      of the face, edge or vertex holding the closest point (Baerentzen & Aanaes 2005);
      exact for a closed, consistently oriented mesh.
  sign="cloudcompare": CloudCompare 2.11's rule, the normal of the closest triangle (the
      first among ties), which can flip next to convex edges (doc/metrics.md).
Identical to `tactile eval --metrics c2m` (field c2m_signed) on the same data. The mesh's
search index is built on the first call and kept with the Mesh. Releases the GIL.
Raises InputError naming the argument for a wrong shape, an empty array or a NaN.)";

}  // namespace

void bind_eval(py::module_& m) {
  m.def(
      "c2m",
      [](py::handle points, const PyMesh& mesh, const std::string& sign, int threads) {
        Points p = to_points(points, "points");
        eval::C2MOptions options;
        options.sign = eval::parse_sign_rule(sign, "sign");
        check_threads(threads);
        options.threads = threads;
        eval::DistanceField field;
        {
          py::gil_scoped_release release;
          eval::c2m_distances(p, mesh.c2m_reference(), options, field);
        }
        return owned_array(std::move(field.c2m_signed));
      },
      py::arg("points"), py::arg("mesh"), py::arg("sign") = "robust", py::arg("threads") = 0,
      kC2MDoc);

  m.def(
      "c2c",
      [](py::handle points, py::handle reference_points, int threads) {
        Points p = to_points(points, "points");
        Points r = to_points(reference_points, "reference_points");
        check_threads(threads);
        eval::C2COptions options;
        options.threads = threads;
        eval::DistanceField field;
        {
          py::gil_scoped_release release;
          eval::c2c_distances(p, r, options, field);
        }
        return py::make_tuple(owned_array(std::move(field.c2c)),
                              owned_array(std::move(field.c2c_delta)));
      },
      py::arg("points"), py::arg("reference_points"), py::arg("threads") = 0,
      R"(c2c(points, reference_points, threads=0) -> (distances (N,), deltas (N, 3))

Cloud-to-cloud distances, mm: for each point its exact nearest reference point (k-d tree;
among equidistant reference points the lowest index), the distance, and
deltas = point - nearest reference point (CloudCompare's split X/Y/Z components).
Identical to `tactile eval --metrics c2c` (fields c2c, c2c_x, c2c_y, c2c_z). Releases
the GIL. Raises InputError for a wrong shape, an empty array or a NaN.)");

  m.def(
      "hausdorff",
      [](py::handle a, py::handle b, std::size_t samples, std::uint64_t seed, int threads) {
        check_threads(threads);
        const Points pa = points_or_samples(a, "a", samples, seed);
        eval::HausdorffResult h;
        if (is_mesh(b)) {
          const PyMesh& mesh = b.cast<const PyMesh&>();
          const Points pb = points_or_samples(b, "b", samples, seed + 1);
          py::gil_scoped_release release;
          h = eval::hausdorff_distance(pa, mesh.c2m_reference(), pb, threads);
        } else {
          const Points pb = to_points(b, "b");
          py::gil_scoped_release release;
          h = eval::hausdorff_distance(pa, pb, threads);
        }
        return hausdorff_dict(h);
      },
      py::arg("a"), py::arg("b"), py::arg("samples") = 200000, py::arg("seed") = 1,
      py::arg("threads") = 0,
      R"(hausdorff(a, b, samples=200000, seed=1, threads=0) -> dict

Hausdorff distances (thesis Eqs 4.18, 4.19), mm, between a and b, each an (N, 3) point
array or a tactile.geom.Mesh. Returns {"a_to_b": h(a, b), "b_to_a": h(b, a),
"symmetric": max of both, "mean_a_to_b", "rms_a_to_b"} where h(A, B) = max over A of the
distance to B. A mesh on the "to" side is exact (closest points on its triangles); on the
"from" side it is represented by `samples` area-uniform random points (seeded: `seed`
for a, seed + 1 for b), which under-estimates by at most the sampling radius.
Releases the GIL.)");

  py::class_<eval::AlignmentResult>(m, "Alignment",
                                    "The result of an alignment (icp, or evaluate's).")
      .def_property_readonly(
          "matrix", [](const eval::AlignmentResult& a) { return Eigen::Matrix4d(a.matrix); },
          "(4, 4) float64: p_target = matrix @ [p_source, 1] (compared -> reference).")
      .def_readonly("rms", &eval::AlignmentResult::rms_mm,
                    "Point-to-point RMS (mm) over the kept pairs at the final pose.")
      .def_readonly("scale", &eval::AlignmentResult::scale)
      .def_readonly("iterations", &eval::AlignmentResult::iterations)
      .def_readonly("converged", &eval::AlignmentResult::converged,
                    "Stopped by the RMS-decrease criterion rather than the iteration cap.")
      .def_readonly("overlap", &eval::AlignmentResult::overlap,
                    "Fraction of the compared points kept at the end.")
      .def_readonly("method", &eval::AlignmentResult::method)
      .def("__repr__", [](const eval::AlignmentResult& a) {
        return "<tactile.eval.Alignment " + a.method + " rms=" + std::to_string(a.rms_mm) +
               " mm, " + std::to_string(a.iterations) + " iterations>";
      });

  m.def(
      "icp",
      [](py::handle source, py::handle target, const std::string& kind, int max_iterations,
         double overlap, std::optional<Eigen::Matrix4d> init, double rms_decrease,
         double max_correspondence, std::size_t sampling_limit, int threads, std::uint64_t seed) {
        const Points s = to_points(source, "source");
        geom::PointCloud t;
        if (is_mesh(target)) {
          const geom::Mesh& mesh = target.cast<const PyMesh&>().mesh();
          t.points = mesh.vertices;
          if (mesh.normals.size() == mesh.vertices.size()) t.normals = mesh.normals;
        } else {
          t.points = to_points(target, "target");
        }
        eval::IcpOptions options;
        options.kind = eval::parse_icp_kind(kind, "kind");
        options.max_iterations = max_iterations;
        options.final_overlap = overlap;
        options.rms_decrease = rms_decrease;
        options.max_correspondence_mm = max_correspondence;
        options.sampling_limit = sampling_limit;
        check_threads(threads);
        options.threads = threads;
        options.seed = seed;
        const Eigen::Matrix4d initial = init ? *init : Eigen::Matrix4d::Identity();
        if (!initial.allFinite()) throw InputError("init", "has a non-finite entry");
        py::gil_scoped_release release;
        return eval::icp(s, t, initial, options);
      },
      py::arg("source"), py::arg("target"), py::arg("kind") = "plane",
      py::arg("max_iterations") = 50, py::arg("overlap") = 1.0, py::arg("init") = py::none(),
      py::arg("rms_decrease") = 1e-6, py::arg("max_correspondence") = kInf,
      py::arg("sampling_limit") = 0, py::arg("threads") = 0, py::arg("seed") = 1,
      R"(icp(source, target, kind="plane", max_iterations=50, overlap=1.0, init=None,
    rms_decrease=1e-6, max_correspondence=inf, sampling_limit=0, threads=0, seed=1)
    -> Alignment

Rigid ICP of source (N, 3) onto target ((M, 3) points, or a Mesh: its vertices and vertex
normals), mm. kind: "point" (point-to-point, closed form per iteration) or "plane"
(point-to-plane; target normals from the Mesh, else PCA of 10 neighbours). overlap:
fraction (0, 1] of closest pairs kept each iteration (trimmed ICP, CloudCompare's final
overlap). Stops when the RMS decreases by less than rms_decrease (mm) or after
max_iterations. init: (4, 4) starting matrix (source -> target). sampling_limit > 0 uses
that many random source points (seeded). Returns .matrix (source -> target) and .rms
(point-to-point RMS over the kept pairs, mm), as `tactile eval --align icp`. Releases
the GIL. doc/alignment.md.)");

  py::class_<eval::DistanceStats>(m, "Stats",
                                  "Statistics of one distance field (mm), as CloudCompare "
                                  "reports them plus RMS and percentiles.")
      .def_readonly("count", &eval::DistanceStats::count, "Valid values.")
      .def_readonly("invalid", &eval::DistanceStats::invalid,
                    "Points without a valid match (beyond max_distance).")
      .def_readonly("mean", &eval::DistanceStats::mean)
      .def_readonly("std", &eval::DistanceStats::std, "Population standard deviation.")
      .def_readonly("rms", &eval::DistanceStats::rms)
      .def_readonly("min", &eval::DistanceStats::min)
      .def_readonly("max", &eval::DistanceStats::max)
      .def_readonly("p50", &eval::DistanceStats::p50)
      .def_readonly("p95", &eval::DistanceStats::p95,
                    "95th percentile (linear interpolation between closest ranks).")
      .def_readonly("p99", &eval::DistanceStats::p99)
      .def(
          "as_dict",
          [](const eval::DistanceStats& s) {
            py::dict d;
            d["count"] = s.count;
            d["invalid"] = s.invalid;
            d["mean"] = s.mean;
            d["std"] = s.std;
            d["rms"] = s.rms;
            d["min"] = s.min;
            d["max"] = s.max;
            d["p50"] = s.p50;
            d["p95"] = s.p95;
            d["p99"] = s.p99;
            return d;
          },
          "The figures as a plain dict.")
      .def("__repr__", [](const eval::DistanceStats& s) {
        return "<tactile.eval.Stats count=" + std::to_string(s.count) +
               " mean=" + std::to_string(s.mean) + " rms=" + std::to_string(s.rms) +
               " max=" + std::to_string(s.max) + ">";
      });

  py::class_<Evaluation, std::shared_ptr<Evaluation>>(
      m, "Evaluation", "The result of tactile.eval.evaluate (what `tactile eval --json` writes).")
      .def_property_readonly(
          "matrix", [](const Evaluation& e) { return Eigen::Matrix4d(e.result.alignment.matrix); },
          "(4, 4) float64, compared -> reference (identity without alignment).")
      .def_property_readonly(
          "alignment", [](const Evaluation& e) { return e.result.alignment; },
          "The Alignment (method 'none' when not aligned).")
      .def_property_readonly(
          "stats",
          [](const Evaluation& e) {
            py::dict d;
            for (const auto& [metric, stats] : e.result.statistics) {
              d[py::str(eval::to_string(metric))] = stats;
            }
            return d;
          },
          "dict metric -> Stats, for the metrics computed: c2m, c2m_signed, c2c, c2c_x,\n"
          "c2c_y, c2c_z.")
      .def_property_readonly(
          "field",
          [](py::object self) {
            const eval::EvaluationResult& r = self.cast<const Evaluation&>().result;
            py::dict d;
            if (!r.field.c2m.empty()) {
              d["c2m"] = values_view(r.field.c2m, self);
              d["c2m_signed"] = values_view(r.field.c2m_signed, self);
              d["c2m_valid"] = bool_array(r.field.c2m_valid);
            }
            if (!r.field.c2c.empty()) {
              d["c2c"] = values_view(r.field.c2c, self);
              const char* names[] = {"c2c_x", "c2c_y", "c2c_z"};
              for (int axis = 0; axis < 3; ++axis)
                d[names[axis]] = owned_array(eval::c2c_component(r.field, axis));
              d["c2c_valid"] = bool_array(r.field.c2c_valid);
            }
            return d;
          },
          "dict name -> (N,) array over the compared points: c2m (unsigned), c2m_signed,\n"
          "c2c, c2c_x, c2c_y, c2c_z (compared - nearest reference), and c2m_valid /\n"
          "c2c_valid (bool; False beyond max_distance, where the value is 0).")
      .def_property_readonly(
          "points",
          [](py::object self) {
            return points_view(self.cast<const Evaluation&>().result.compared_points, self);
          },
          "(N, 3) compared points after alignment (reference frame), mm.")
      .def_property_readonly(
          "hausdorff",
          [](const Evaluation& e) -> py::object {
            if (!e.result.hausdorff) return py::none();
            const eval::HausdorffResult& h = *e.result.hausdorff;
            py::dict d;
            d["ref_to_cmp"] = h.ref_to_cmp;
            d["cmp_to_ref"] = h.cmp_to_ref;
            d["symmetric"] = h.symmetric;
            d["mean_cmp_to_ref"] = h.mean_cmp_to_ref;
            d["rms_cmp_to_ref"] = h.rms_cmp_to_ref;
            return std::move(d);
          },
          "dict (ref_to_cmp, cmp_to_ref, symmetric, mean_cmp_to_ref, rms_cmp_to_ref) when\n"
          "'hausdorff' was among the metrics, else None.")
      .def_property_readonly("warnings", [](const Evaluation& e) { return e.result.warnings; })
      .def_property_readonly("timings", [](const Evaluation& e) {
        py::dict d;
        for (const auto& [step, seconds] : e.result.timings) d[py::str(step)] = seconds;
        return d;
      });

  m.def(
      "evaluate",
      [](py::handle reference, py::handle compared, const std::string& align,
         const std::vector<std::string>& metrics, const std::string& sign, std::size_t samples,
         std::size_t reference_samples, std::uint64_t seed, double max_distance,
         const std::string& icp_kind, int icp_iterations, double icp_overlap, int threads) {
        eval::Geometry ref =
            is_mesh(reference)
                ? eval::Geometry(reference.cast<const PyMesh&>().mesh())
                : eval::Geometry(geom::PointCloud{to_points(reference, "reference"), {}, {}});
        eval::Geometry cmp =
            is_mesh(compared)
                ? eval::Geometry(compared.cast<const PyMesh&>().mesh())
                : eval::Geometry(geom::PointCloud{to_points(compared, "compared"), {}, {}});
        eval::EvaluationOptions o;
        if (samples == 0) throw InputError("samples", "must be > 0");
        if (reference_samples == 0) throw InputError("reference_samples", "must be > 0");
        o.compared_sampling.count = samples;
        o.compared_sampling.seed = seed;
        o.reference_sampling.count = reference_samples;
        o.reference_sampling.seed = seed + 1;
        o.align = eval::parse_align_method(align, "align");
        // Point pairs come from a file: not a NumPy workflow (use icp, auto or best).
        if (o.align == eval::AlignMethod::Pairs) {
          throw InputError("align",
                           "'pairs' needs a point-pairs file: use the CLI "
                           "(tactile eval --align pairs:FILE), or none, icp, auto, best");
        }
        o.icp.kind = eval::parse_icp_kind(icp_kind, "icp_kind");
        o.icp.max_iterations = icp_iterations;
        o.icp.final_overlap = icp_overlap;
        check_threads(threads);
        o.icp.threads = o.coarse.threads = o.threads = threads;
        o.icp.seed = o.coarse.seed = seed;
        o.c2c = o.c2m = o.hausdorff = o.thesis_octree = false;
        for (const std::string& metric : metrics) {
          if (metric == "c2c") {
            o.c2c = true;
          } else if (metric == "c2m") {
            o.c2m = true;
          } else if (metric == "hausdorff") {
            o.hausdorff = true;
          } else if (metric == "octree") {
            o.thesis_octree = true;
          } else {
            throw InputError("metrics",
                             "'" + metric + "' is not one of c2c, c2m, hausdorff, octree");
          }
        }
        o.sign = eval::parse_sign_rule(sign, "sign");
        o.max_distance = max_distance;
        auto out = std::make_shared<Evaluation>();
        py::gil_scoped_release release;
        out->result = eval::evaluate(ref, cmp, o);
        return out;
      },
      py::arg("reference"), py::arg("compared"), py::arg("align") = "none",
      py::arg("metrics") = std::vector<std::string>{"c2m", "c2c"}, py::arg("sign") = "robust",
      py::arg("samples") = 100000, py::arg("reference_samples") = 200000, py::arg("seed") = 1,
      py::arg("max_distance") = kInf, py::arg("icp_kind") = "plane", py::arg("icp_iterations") = 50,
      py::arg("icp_overlap") = 1.0, py::arg("threads") = 0,
      R"(evaluate(reference, compared, align="none", metrics=("c2m", "c2c"), sign="robust",
         samples=100000, reference_samples=200000, seed=1, max_distance=inf,
         icp_kind="plane", icp_iterations=50, icp_overlap=1.0, threads=0) -> Evaluation

One evaluation as `tactile eval` runs it (same defaults, same numbers): reference and
compared are each a tactile.geom.Mesh or (N, 3) points, mm. A compared mesh is sampled
(`samples` area-uniform points, seed `seed`); a reference mesh is sampled
(`reference_samples`, seed + 1) for C2C, Hausdorff and alignment, and used exactly for
C2M. align: "none", "icp" (icp_kind "plane" or "point") or "auto" (coarse alignment then
ICP). metrics: any of "c2m" (needs a mesh reference), "c2c", "hausdorff", "octree".
sign: C2M sign rule (see c2m). Points farther than max_distance are invalid (0, counted
apart). Returns .matrix (4, 4, compared -> reference), .stats (dict name -> Stats),
.field (dict of per-point arrays), .points, .hausdorff, .warnings. Releases the GIL.)");
}

}  // namespace tactile::python
