#include "tactile/geom/tessellate.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

PatchGrid sphere_patches(PatchMethod method) {
  const SphereSurface sphere({0, 0, 0}, 60.0);
  PatchGridOptions options;
  options.method = method;
  return PatchGrid(sample_contact_grid(sphere, -40, -30, 20, 4, 5), options);
}

TessellationOptions samples(int k) {
  TessellationOptions options;
  options.samples_per_side = k;
  return options;
}

TEST(Tessellate, LatticeSharesBoundaryVerticesSoTheMeshHasNoCracks) {
  for (PatchMethod method : {PatchMethod::Thesis, PatchMethod::Hermite}) {
    const PatchGrid patches = sphere_patches(method);
    const Mesh mesh = tessellate(patches, samples(9));
    // (3 * 8 + 1) x (4 * 8 + 1) shared vertices, two triangles per lattice cell.
    EXPECT_EQ(mesh.vertex_count(), 25u * 33u);
    EXPECT_EQ(mesh.triangle_count(), 2u * 24u * 32u);
    const EdgeReport edges = edge_report(mesh);
    EXPECT_EQ(edges.non_manifold_edges, 0u);  // every interior edge: two triangles, opposite
    EXPECT_EQ(edges.boundary_edges, 2u * (24u + 32u));
  }
}

TEST(Tessellate, TrianglesFaceTheContactNormals) {
  const Mesh mesh = tessellate(sphere_patches(PatchMethod::Hermite), samples(5));
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const Eigen::Vector3d centroid =
        (mesh.vertices[mesh.triangles[t][0]] + mesh.vertices[mesh.triangles[t][1]] +
         mesh.vertices[mesh.triangles[t][2]]) /
        3.0;
    EXPECT_GT(triangle_normal(mesh, t).dot(centroid.normalized()), 0.9);
  }
  ASSERT_EQ(mesh.normals.size(), mesh.vertices.size());
  EXPECT_GT(mesh.normals[0].dot(mesh.vertices[0].normalized()), 0.999);
}

TEST(Tessellate, SolidIsWatertightAndOutwardOriented) {
  TessellationOptions options;
  options.samples_per_side = 6;
  options.solid = true;
  const Mesh solid = tessellate(sphere_patches(PatchMethod::Hermite), options);
  EXPECT_TRUE(edge_report(solid).watertight());
  EXPECT_GT(signed_volume(solid), 0.0);
}

TEST(Tessellate, FewerThanTwoSamplesIsAnInputError) {
  EXPECT_THROW(tessellate(sphere_patches(PatchMethod::Thesis), samples(1)), InputError);
}

}  // namespace
}  // namespace tactile::geom
