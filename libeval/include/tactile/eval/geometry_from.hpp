#pragma once
// An evaluation's input (Geometry) from data in memory rather than a file, with the same
// layout read_geometry gives: for a mesh, the cloud holds its vertices (and its vertex
// normals when it has one per vertex).
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/mesh.hpp"
#include "tactile/geom/point_cloud.hpp"

namespace tactile::eval {

Geometry geometry_from_mesh(geom::Mesh mesh);
Geometry geometry_from_cloud(geom::PointCloud cloud);

}  // namespace tactile::eval
