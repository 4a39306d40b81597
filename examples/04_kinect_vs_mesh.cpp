// Example 04: a Kinect point cloud against a ground-truth mesh (thesis Section 4.1.8,
// Tables 5.2 and 5.3): align the cloud to the mesh, then C2M and C2C statistics.
//
//   example_04_kinect_vs_mesh MESH.stl [CLOUD.pcd|CLOUD.ply [SCALE]] [-o SAVED.ply]
//
// Without a cloud the example simulates one: a Kinect v1 frame (libsense's simulator:
// lateral and axial noise, disparity quantisation, grazing and shadowed pixels dropped)
// looking straight down at the mesh from 700 mm, seed 1. A real capture in metres (PCD
// from the ROS driver) takes SCALE 1000. -o saves the cloud that was evaluated (mm, PLY).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/sense/kinect_simulator.hpp"

int main(int argc, char** argv) {
  std::string save;
  if (argc >= 3 && std::string(argv[argc - 2]) == "-o") {
    save = argv[argc - 1];
    argc -= 2;
  }
  if (argc < 2 || argc > 4) {
    std::fprintf(stderr, "usage: %s MESH.stl [CLOUD [SCALE]] [-o SAVED.ply]\n", argv[0]);
    return 2;
  }
  using namespace tactile;
  try {
    const geom::Mesh mesh = geom::read_mesh(argv[1]);
    geom::PointCloud cloud;
    if (argc >= 3) {
      eval::CloudReadOptions read;
      read.scale = argc == 4 ? std::atof(argv[3]) : 1.0;
      read.drop_non_finite = true;  // an organized Kinect cloud marks missing pixels NaN
      cloud = eval::read_cloud(argv[2], read);
    } else {
      const geom::BoundingBox box = geom::bounding_box(mesh);
      const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
      sense::KinectPose pose;
      pose.position = centre + Eigen::Vector3d(0, 0, 700);  // mm above the surface
      pose.look_at = centre;
      sense::KinectSimulatorOptions kinect;
      kinect.seed = 1;
      cloud = sense::simulate_kinect(mesh, pose, kinect).cloud;
    }
    if (!save.empty()) eval::write_cloud_ply(save, cloud);

    eval::EvaluationOptions options;
    // The better of automatic alignment and ICP from the cloud's own frame (a simulated
    // or calibrated camera already puts it close): the rule of the thesis' tables.
    options.align = eval::AlignMethod::Best;
    options.hausdorff = options.thesis_octree = false;
    const eval::EvaluationResult r =
        eval::evaluate(eval::Geometry(mesh), eval::Geometry(cloud), options);
    std::printf("%zu Kinect points, alignment %s (RMS %.4f mm)\n", cloud.size(),
                r.alignment.method.c_str(), r.alignment.rms_mm);
    for (const eval::Metric m : {eval::Metric::C2M, eval::Metric::C2MSigned, eval::Metric::C2C}) {
      const eval::DistanceStats& s = r.stats(m);
      std::printf("%-10s %.4f ± %.4f mm\n", eval::to_string(m), s.mean, s.std);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
