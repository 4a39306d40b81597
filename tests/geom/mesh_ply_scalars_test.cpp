// PLY meshes with scalar_ vertex fields (write_mesh_ply), and the GPIS NURBS through CAD.
#include <gtest/gtest.h>

#include <cstring>

#include "mesh_io_test_support.hpp"
#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/cad_export.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/gp_implicit_surface.hpp"
#include "tactile/geom/gpis_reconstruction.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/optional_part.hpp"

namespace tactile::geom {
namespace {

using testing_support::read_bytes;
using testing_support::ScratchDir;

Mesh two_triangles() {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  return m;
}

TEST(MeshPlyScalars, WritesScalarFieldsAfterTheCoordinatesAndReadsBackAsAMesh) {
  const ScratchDir dir;
  const std::string path = dir.file("m.ply");
  const std::vector<double> sigma = {0.5, 0.25, 0.125, 1.0 / 3.0};
  write_mesh_ply(path, two_triangles(), {{"sigma", sigma}});
  const std::string bytes = read_bytes(path);
  const std::size_t end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  const std::string header = bytes.substr(0, end);
  EXPECT_NE(header.find("property double z\nproperty double scalar_sigma\nelement face 2"),
            std::string::npos)
      << header;
  // Vertex 1: x y z sigma, little-endian doubles.
  double value = 0.0;
  std::memcpy(&value, bytes.data() + end + 11 + 32 + 24, 8);
  EXPECT_EQ(value, 0.25);
  const Mesh back = read_mesh(path);
  EXPECT_EQ(back.vertices, two_triangles().vertices);
  EXPECT_EQ(back.triangles, two_triangles().triangles);
}

TEST(MeshPlyScalars, RejectsBadFieldsAndLeavesNoFile) {
  const ScratchDir dir;
  const std::string path = dir.file("m.ply");
  EXPECT_THROW(write_mesh_ply(path, two_triangles(), {{"sigma", {1.0}}}), InputError);
  EXPECT_THROW(write_mesh_ply(path, two_triangles(), {{"a b", {1, 2, 3, 4}}}), InputError);
  EXPECT_THROW(write_mesh_ply(path, two_triangles(), {{"s", {1, 2, std::nan(""), 4}}}), InputError);
  EXPECT_THROW(write_mesh_ply(dir.file("m.stl"), two_triangles(), {}), InputError);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(MeshPlyScalars, GpisNurbsGoesThroughStepUnchanged) {
  if (!tactile::geom::part_available("cad")) {
    GTEST_SKIP() << "the CAD part (OpenCASCADE) is not in this build";
  }
  const SphereSurface sphere({0, 0, 0}, 60.0);
  const GpImplicitSurface s(sample_contact_grid(sphere, -40, -40, 20, 5, 5).contacts());
  GpisReconstructionOptions o;
  o.step = 2.0;
  const GpisReconstruction r = reconstruct_gpis(s, o);
  const ScratchDir dir;
  write_step(dir.file("g.stp"), {r.nurbs->surface});
  const std::vector<NurbsSurface> back = read_cad_surfaces(dir.file("g.stp"));
  ASSERT_EQ(back.size(), 1u);
  for (double u : {0.0, 0.3, 1.0}) {
    for (double v : {0.0, 0.7}) {
      EXPECT_LT((back[0].point(u, v) - r.nurbs->surface.point(u, v)).norm(), 1e-9);
    }
  }
}

}  // namespace
}  // namespace tactile::geom
