// tactile kinect load|capture|simulate|compare: Kinect v1 depth and clouds -> region of
// interest -> cloud file (mm); compare also aligns the cloud to a reference and measures it
// (libeval's evaluate(), the same report as `tactile eval`).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "eval_report.hpp"
#include "recording_options.hpp"
#include "report_util.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/sense/bag_point_cloud.hpp"
#include "tactile/sense/cloud_roi.hpp"
#include "tactile/sense/depth_image_io.hpp"
#include "tactile/sense/depth_to_cloud.hpp"
#include "tactile/sense/fakenect_dump.hpp"
#include "tactile/sense/kinect_capture.hpp"
#include "tactile/sense/kinect_simulator.hpp"

namespace tactile::cli {
namespace {

namespace fs = std::filesystem;

// Comma-separated numbers, exactly one of the counts in `counts`.
std::vector<double> parse_numbers(const std::string& text, const std::string& option,
                                  std::initializer_list<std::size_t> counts) {
  std::vector<double> values;
  std::stringstream stream(text);
  std::string field;
  while (std::getline(stream, field, ',')) {
    char* end = nullptr;
    const double value = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(value)) {
      throw InputError(option, "'" + field + "' is not a finite number");
    }
    values.push_back(value);
  }
  for (std::size_t n : counts) {
    if (values.size() == n) return values;
  }
  std::string expected;
  for (std::size_t n : counts) expected += (expected.empty() ? "" : " or ") + std::to_string(n);
  throw InputError(option, "expected " + expected + " comma-separated numbers, got " +
                               std::to_string(values.size()));
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// The output must be a cloud format we write: checked before any work is done.
void check_cloud_output(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".ply" && ext != ".xyz" && ext != ".txt" && ext != ".asc") {
    throw InputError(path, "output cloud must be .ply, .xyz, .txt or .asc");
  }
}

void write_cloud(const std::string& path, const geom::PointCloud& cloud) {
  if (lower_extension(path) == ".ply") {
    eval::write_cloud_ply(path, cloud);
  } else {
    eval::write_cloud_xyz(path, cloud);
  }
}

// --crop / --remove-plane / --cluster / --cluster-near / --sor, shared by load and simulate.
struct RoiArguments {
  std::string crop;
  double plane_distance = 0;
  double cluster_tolerance = 0;
  std::string cluster_near;
  std::string sor;
};

void add_roi_options(CLI::App& app, RoiArguments& roi) {
  app.add_option("--crop", roi.crop, "crop box xmin,xmax,ymin,ymax,zmin,zmax (mm, cloud frame)");
  app.add_option("--remove-plane", roi.plane_distance,
                 "remove the dominant plane (RANSAC), inlier distance D mm");
  app.add_option("--cluster", roi.cluster_tolerance,
                 "keep one Euclidean cluster (tolerance mm): the largest, or see --cluster-near");
  app.add_option("--cluster-near", roi.cluster_near, "keep the cluster nearest to x,y,z (mm)");
  app.add_option("--sor", roi.sor, "statistical outlier removal K,STD (neighbours, std factor)");
}

sense::RoiOptions roi_options(const RoiArguments& a) {
  sense::RoiOptions o;
  if (!a.crop.empty()) {
    const std::vector<double> v = parse_numbers(a.crop, "--crop", {6});
    o.crop = sense::CropBox{Eigen::Vector3d(v[0], v[2], v[4]), Eigen::Vector3d(v[1], v[3], v[5])};
  }
  if (a.plane_distance != 0) {
    if (!(a.plane_distance > 0)) throw InputError("--remove-plane", "distance must be > 0");
    o.plane = sense::PlaneRemovalOptions{a.plane_distance, 1000};
  }
  if (a.cluster_tolerance != 0 || !a.cluster_near.empty()) {
    if (!(a.cluster_tolerance > 0)) {
      throw InputError("--cluster", "give a tolerance > 0 (mm)");
    }
    sense::ClusterOptions c;
    c.tolerance_mm = a.cluster_tolerance;
    if (!a.cluster_near.empty()) {
      const std::vector<double> v = parse_numbers(a.cluster_near, "--cluster-near", {3});
      c.near = Eigen::Vector3d(v[0], v[1], v[2]);
    }
    o.cluster = c;
  }
  if (!a.sor.empty()) {
    const std::vector<double> v = parse_numbers(a.sor, "--sor", {2});
    if (v[0] < 1 || v[0] != std::floor(v[0]) || v[0] > 1e6) {
      throw InputError("--sor", "K must be a whole number >= 1");
    }
    o.outliers = sense::OutlierRemovalOptions{static_cast<int>(v[0]), v[1]};
  }
  return o;
}

// Applies the ROI chain (when any step is set), prints a line per step, returns the cloud.
geom::PointCloud apply_roi(const geom::PointCloud& cloud, const RoiArguments& arguments,
                           nlohmann::json& summary) {
  const sense::RoiOptions options = roi_options(arguments);
  if (!options.crop && !options.plane && !options.cluster && !options.outliers) {
    if (cloud.empty()) throw InputError("kinect", "the cloud is empty");
    return cloud;
  }
  sense::RoiResult result = sense::isolate_roi(cloud, options);
  for (const sense::RoiStep& step : result.log) {
    summary["roi"].push_back(
        {{"step", step.name}, {"points_in", step.points_in}, {"points_out", step.points_out}});
  }
  if (result.plane) {
    summary["plane"] = {result.plane->x(), result.plane->y(), result.plane->z(), result.plane->w()};
  }
  return std::move(result.cloud);
}

// "kinect COMMAND: N points from SOURCE" and a line per region-of-interest step.
void print_source_and_roi(const char* command, const nlohmann::json& summary) {
  std::printf("kinect %s: %zu points from %s\n", command, summary["points_in"].get<std::size_t>(),
              summary["source"].get<std::string>().c_str());
  if (summary.contains("roi")) {
    for (const nlohmann::json& step : summary["roi"]) {
      std::printf("  %-8s %zu -> %zu points\n", step["step"].get<std::string>().c_str(),
                  step["points_in"].get<std::size_t>(), step["points_out"].get<std::size_t>());
    }
  }
}

void print_summary(const char* command, const nlohmann::json& summary) {
  print_source_and_roi(command, summary);
  std::printf("  wrote %zu points to %s\n", summary["points_out"].get<std::size_t>(),
              summary["output"].get<std::string>().c_str());
}

// Writes the cloud (and the summary JSON, and extra staged outputs) together.
void commit_outputs(const std::string& output, const geom::PointCloud& cloud,
                    nlohmann::json& summary, const std::string& summary_path,
                    geom::StagedOutputs& outputs) {
  summary["points_out"] = cloud.size();
  summary["output"] = output;
  outputs.stage(output, [&](const std::string& tmp) { write_cloud(tmp, cloud); });
  if (!summary_path.empty()) {
    outputs.stage(summary_path, [&](const std::string& tmp) { write_json(tmp, summary); });
  }
  outputs.commit();
}

sense::RawDisparityModel disparity_model(const std::string& name) {
  return name == "burrus" ? sense::burrus_raw_disparity_model() : sense::ros_raw_disparity_model();
}

// ---------------------------------------------------------------------------------- load

struct LoadOptions {
  std::string depth;
  double scale = 1.0;
  std::string cloud;
  std::string units;
  std::string topic;
  bool salvage = false;  // --salvage: the complete chunks of a bag cut short
  std::string fakenect;
  std::size_t frame = 0;
  std::string disparity = "ros";
  std::string intrinsics;
  RoiArguments roi;
  std::string output;
  std::string summary;
};

geom::PointCloud load_source(const LoadOptions& o, nlohmann::json& summary) {
  const int sources = !o.depth.empty() + !o.cloud.empty() + !o.fakenect.empty();
  if (sources != 1) {
    throw InputError("kinect load", "give exactly one of --depth, --cloud, --fakenect");
  }
  const sense::CameraIntrinsics intrinsics =
      o.intrinsics.empty() ? sense::ros_default_intrinsics()
                           : sense::parse_intrinsics(o.intrinsics, "--intrinsics");
  if (!o.depth.empty()) {
    sense::DepthImageReadOptions read;
    read.mm_per_unit = o.scale;
    const sense::DepthImage image = sense::read_depth_image(o.depth, read);
    if (image.width != intrinsics.width || image.height != intrinsics.height) {
      throw InputError(o.depth, "depth image is " + std::to_string(image.width) + "x" +
                                    std::to_string(image.height) + ", intrinsics are for " +
                                    std::to_string(intrinsics.width) + "x" +
                                    std::to_string(intrinsics.height) +
                                    " (give --intrinsics fx,fy,cx,cy,width,height)");
    }
    summary["source"] = o.depth;
    summary["mm_per_unit"] = o.scale;
    summary["intrinsics"] = {intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy};
    return sense::depth_to_cloud(image, intrinsics);
  }
  if (!o.fakenect.empty()) {
    const std::vector<sense::KinectFrame> frames =
        sense::read_fakenect_dump(o.fakenect, disparity_model(o.disparity));
    if (o.frame >= frames.size()) {
      throw InputError(o.fakenect, "frame " + std::to_string(o.frame) +
                                       " requested, the dump has " + std::to_string(frames.size()));
    }
    summary["source"] = o.fakenect + " frame " + std::to_string(o.frame);
    summary["disparity_model"] = o.disparity;
    summary["intrinsics"] = {intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy};
    return sense::depth_to_cloud(frames[o.frame].depth, intrinsics);
  }
  const std::string ext = lower_extension(o.cloud);
  if (ext == ".bag") {
    // sensor_msgs/PointCloud2 is in metres by definition; the reader converts to mm.
    if (!o.units.empty() && o.units != "m") {
      throw InputError("--units", "PointCloud2 in a .bag is always in metres");
    }
    const sense::BagPointCloud message =
        read_salvaged(o.cloud, o.salvage, [&](const std::string& file) {
          return sense::read_bag_point_cloud_message(file, o.topic);
        });
    summary["source"] = o.cloud + " topic " + message.topic;
    summary["frame_id"] = message.frame_id;
    summary["units"] = "m";
    return message.cloud;
  }
  if (!o.topic.empty()) throw InputError("--topic", "only for .bag clouds");
  if (o.salvage) throw InputError("--salvage", "only for .bag clouds");
  // PCL/ROS write PCD in metres; PLY and XYZ files of this toolkit are in mm.
  const std::string units = o.units.empty() ? (ext == ".pcd" ? "m" : "mm") : o.units;
  eval::CloudReadOptions read;
  read.scale = units == "m" ? 1000.0 : 1.0;
  read.drop_non_finite = true;  // the invalid pixels of organised Kinect clouds
  eval::CloudReadReport report;
  geom::PointCloud cloud = eval::read_cloud(o.cloud, read, &report);
  summary["source"] = o.cloud;
  summary["units"] = units;
  summary["dropped_non_finite"] = report.dropped_non_finite;
  return cloud;
}

int run_load(const LoadOptions& o) {
  check_cloud_output(o.output);
  nlohmann::json summary;
  const geom::PointCloud cloud = load_source(o, summary);
  summary["points_in"] = cloud.size();
  const geom::PointCloud kept = apply_roi(cloud, o.roi, summary);
  geom::StagedOutputs outputs;
  commit_outputs(o.output, kept, summary, o.summary, outputs);
  print_summary("load", summary);
  return 0;
}

// ------------------------------------------------------------------------------- capture

struct CaptureOptions {
  std::string folder;
  int frames = 1;
  bool no_rgb = false;
};

int run_capture(const CaptureOptions& o) {
  if (fs::exists(fs::path(o.folder) / "INDEX.txt")) {
    throw InputError(o.folder, "already holds a dump (INDEX.txt)");
  }
  sense::KinectCaptureOptions options;
  options.rgb = !o.no_rgb;
  sense::KinectCapture capture(options);
  std::vector<sense::KinectFrame> frames;
  for (int k = 0; k < o.frames; ++k) frames.push_back(capture.grab());
  sense::write_fakenect_dump(o.folder, frames);
  std::printf(
      "kinect capture: %d frame(s) written to %s (fakenect dump; load with "
      "`tactile kinect load --fakenect %s`)\n",
      o.frames, o.folder.c_str(), o.folder.c_str());
  return 0;
}

// ------------------------------------------------------------------------------ simulate

struct SimulateOptions {
  std::string mesh;
  std::string pose;
  double distance = 800.0;
  std::uint64_t seed = 1;
  bool no_noise = false;
  bool no_shadows = false;
  double max_incidence = 70.0;
  std::string intrinsics;
  std::string depth;
  RoiArguments roi;
  std::string output;
  std::string summary;
};

sense::KinectPose simulation_pose(const SimulateOptions& o, const geom::Mesh& mesh) {
  sense::KinectPose pose;
  if (!o.pose.empty()) {
    const std::vector<double> v = parse_numbers(o.pose, "--pose", {6, 9});
    pose.position = Eigen::Vector3d(v[0], v[1], v[2]);
    pose.look_at = Eigen::Vector3d(v[3], v[4], v[5]);
    if (v.size() == 9) pose.up = Eigen::Vector3d(v[6], v[7], v[8]);
    return pose;
  }
  if (!(o.distance > 0)) throw InputError("--distance", "must be > 0 (mm)");
  const geom::BoundingBox box = geom::bounding_box(mesh);
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  pose.position = centre + Eigen::Vector3d(0, 0, o.distance);
  pose.look_at = centre;
  return pose;
}

int run_simulate(const SimulateOptions& o) {
  check_cloud_output(o.output);
  if (!o.depth.empty() && lower_extension(o.depth) != ".png") {
    throw InputError(o.depth, "depth images are written as .png");
  }
  const geom::Mesh mesh = geom::read_mesh(o.mesh);
  sense::KinectSimulatorOptions options;
  if (!o.intrinsics.empty())
    options.intrinsics = sense::parse_intrinsics(o.intrinsics, "--intrinsics");
  options.seed = o.seed;
  options.lateral_noise = options.axial_noise = options.quantise = !o.no_noise;
  options.projector_shadows = !o.no_shadows;
  options.max_incidence_deg = o.max_incidence;
  const sense::KinectPose pose = simulation_pose(o, mesh);
  const sense::KinectSimulation sim = sense::simulate_kinect(mesh, pose, options);

  nlohmann::json summary;
  summary["source"] = o.mesh + " (simulated, seed " + std::to_string(o.seed) + ")";
  summary["pose"] = {{"position", {pose.position.x(), pose.position.y(), pose.position.z()}},
                     {"look_at", {pose.look_at.x(), pose.look_at.y(), pose.look_at.z()}}};
  summary["seed"] = o.seed;
  summary["noise"] = !o.no_noise;
  summary["pixels"] = {{"missed", sim.missed},
                       {"grazing", sim.grazing},
                       {"shadowed", sim.shadowed},
                       {"out_of_range", sim.out_of_range}};
  summary["points_in"] = sim.cloud.size();
  if (sim.cloud.empty()) {
    throw InputError(o.mesh, "the simulated Kinect sees none of the mesh from this pose");
  }
  const geom::PointCloud kept = apply_roi(sim.cloud, o.roi, summary);
  geom::StagedOutputs outputs;
  if (!o.depth.empty()) {
    outputs.stage(o.depth, [&](const std::string& tmp) { sense::write_depth_png(tmp, sim.depth); });
    summary["depth_image"] = o.depth;
  }
  commit_outputs(o.output, kept, summary, o.summary, outputs);
  print_summary("simulate", summary);
  return 0;
}

// ------------------------------------------------------------------------------- compare

struct CompareOptions {
  LoadOptions load;  // --cloud, --units, --topic and the region of interest
  std::string reference;
  std::string align = "auto";
  std::size_t samples = 200000;
  std::uint64_t seed = 1;
  std::string json;
  std::string heatmap;
  std::string ply;
};

eval::EvaluationOptions compare_evaluation_options(const CompareOptions& o) {
  eval::EvaluationOptions options;
  options.align = eval::parse_align_method(o.align);
  options.reference_sampling.count = o.samples;
  options.reference_sampling.seed = o.seed;
  options.coarse.seed = options.icp.seed = o.seed;
  options.thesis_octree = false;
  return options;
}

int run_compare(const CompareOptions& o) {
  if (!o.ply.empty() && lower_extension(o.ply) != ".ply") throw InputError(o.ply, "must be .ply");
  if (!o.heatmap.empty() && lower_extension(o.heatmap) != ".png") {
    throw InputError(o.heatmap, "must be .png");
  }
  eval::Geometry reference = eval::read_geometry(o.reference);
  nlohmann::json summary;
  const geom::PointCloud cloud = load_source(o.load, summary);
  summary["points_in"] = cloud.size();
  const eval::Geometry compared(apply_roi(cloud, o.load.roi, summary));
  const eval::EvaluationResult result =
      eval::evaluate(reference, compared, compare_evaluation_options(o));

  geom::StagedOutputs outputs;
  if (!o.json.empty()) {
    nlohmann::json json = evaluation_json(result, o.reference, summary["source"]);
    json["kinect"] = summary;
    outputs.stage(o.json, [&](const std::string& tmp) { write_json(tmp, json); });
  }
  if (!o.heatmap.empty()) {
    outputs.stage(o.heatmap, [&](const std::string& tmp) { write_distance_heatmap(tmp, result); });
  }
  if (!o.ply.empty()) {
    outputs.stage(o.ply, [&](const std::string& tmp) {
      eval::write_cloud_ply(tmp, eval::distances_as_cloud(result));
    });
  }
  outputs.commit();
  print_source_and_roi("compare", summary);
  print_evaluation(result);
  return 0;
}

}  // namespace

Command add_kinect_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "kinect",
      "Kinect v1: load depth images / clouds / fakenect dumps, capture, simulate, compare");
  app->require_subcommand(1);

  auto load = std::make_shared<LoadOptions>();
  CLI::App* load_app = app->add_subcommand(
      "load", "depth image, cloud or fakenect dump -> region of interest -> cloud (mm)");
  load_app->add_option("--depth", load->depth, "16-bit PNG/TIFF/PGM or float TIFF depth image");
  load_app->add_option("--scale", load->scale,
                       "depth image: mm per stored unit (1 OpenNI/PCL, 0.2 TUM)");
  load_app->add_option("--intrinsics", load->intrinsics,
                       "fx,fy,cx,cy[,width,height] (default 525,525,319.5,239.5,640,480)");
  load_app->add_option("--cloud", load->cloud,
                       "cloud file: .pcd, .ply, .xyz/.txt/.asc, or .bag (sensor_msgs/PointCloud2)");
  load_app->add_option("--units", load->units, "cloud units: m or mm (default m for .pcd, else mm)")
      ->check(CLI::IsMember({"m", "mm"}));
  load_app->add_option("--topic", load->topic, ".bag only: the PointCloud2 topic");
  add_salvage_flag(*load_app, load->salvage);
  load_app->add_option("--fakenect", load->fakenect, "fakenect dump folder (INDEX.txt)");
  load_app->add_option("--frame", load->frame, "fakenect: which depth frame (0-based)");
  load_app
      ->add_option("--disparity", load->disparity,
                   "fakenect: raw -> depth model, ros (351.3/(1092.5-raw)) or burrus")
      ->check(CLI::IsMember({"ros", "burrus"}));
  add_roi_options(*load_app, load->roi);
  load_app->add_option("-o,--output", load->output, "output cloud (.ply, .xyz)")->required();
  load_app->add_option("--summary", load->summary, "write a JSON summary here");

  auto capture = std::make_shared<CaptureOptions>();
  CLI::App* capture_app =
      app->add_subcommand("capture", "live Kinect (libfreenect) -> fakenect dump folder");
  capture_app->add_option("-o,--output", capture->folder, "dump folder (created)")->required();
  capture_app->add_option("--frames", capture->frames, "number of frames")
      ->check(CLI::Range(1, 100000));
  capture_app->add_flag("--no-rgb", capture->no_rgb, "depth only");

  auto simulate = std::make_shared<SimulateOptions>();
  CLI::App* simulate_app = app->add_subcommand(
      "simulate", "ray-cast a mesh with the Kinect v1 error model -> cloud (world frame, mm)");
  simulate_app->add_option("--mesh", simulate->mesh, "ground-truth mesh (STL/PLY/OBJ, mm)")
      ->required();
  simulate_app->add_option("--pose", simulate->pose,
                           "px,py,pz,lx,ly,lz[,ux,uy,uz]: camera position, look-at, up (mm)");
  simulate_app->add_option("--distance", simulate->distance,
                           "without --pose: camera this far above the mesh's box centre, "
                           "looking down (mm, default 800)");
  simulate_app->add_option("--seed", simulate->seed, "noise seed (same seed, same cloud)");
  simulate_app->add_flag("--no-noise", simulate->no_noise,
                         "no lateral/axial noise and no quantisation (dropouts stay)");
  simulate_app->add_flag("--no-shadows", simulate->no_shadows, "no projector shadows");
  simulate_app->add_option("--max-incidence", simulate->max_incidence,
                           "no return beyond this incidence angle (degrees, default 70)");
  simulate_app->add_option("--intrinsics", simulate->intrinsics, "fx,fy,cx,cy[,width,height]");
  simulate_app->add_option("--depth", simulate->depth,
                           "also write the depth image (16-bit PNG, mm)");
  add_roi_options(*simulate_app, simulate->roi);
  simulate_app->add_option("-o,--output", simulate->output, "output cloud (.ply, .xyz)")
      ->required();
  simulate_app->add_option("--summary", simulate->summary, "write a JSON summary here");

  auto compare = std::make_shared<CompareOptions>();
  CLI::App* compare_app = app->add_subcommand(
      "compare",
      "cloud -> region of interest -> align to a reference -> distances (as tactile eval)");
  compare_app
      ->add_option("--cloud", compare->load.cloud,
                   "cloud file: .pcd, .ply, .xyz/.txt/.asc, or .bag (sensor_msgs/PointCloud2)")
      ->required();
  compare_app
      ->add_option("--units", compare->load.units, "cloud units: m or mm (default m for .pcd)")
      ->check(CLI::IsMember({"m", "mm"}));
  compare_app->add_option("--topic", compare->load.topic, ".bag only: the PointCloud2 topic");
  add_salvage_flag(*compare_app, compare->load.salvage);
  compare_app->add_option("--reference", compare->reference, "reference mesh or cloud (mm)")
      ->required();
  add_roi_options(*compare_app, compare->load.roi);
  compare_app
      ->add_option("--align", compare->align,
                   "auto (coarse + ICP), icp (from the cloud's frame), best (both, the lower "
                   "ICP RMS) or none")
      ->check(CLI::IsMember(
          {eval::to_string(eval::AlignMethod::Auto), eval::to_string(eval::AlignMethod::Icp),
           eval::to_string(eval::AlignMethod::Best), eval::to_string(eval::AlignMethod::None)}))
      ->capture_default_str();
  compare_app->add_option("--samples", compare->samples, "points sampled on a reference mesh")
      ->check(CLI::Range(std::size_t{100}, std::size_t{10000000}))
      ->capture_default_str();
  compare_app->add_option("--seed", compare->seed, "sampling and alignment seed");
  compare_app->add_option("--json", compare->json, "write the evaluation JSON here");
  compare_app->add_option("--heatmap", compare->heatmap, "write a distance heat map (.png)");
  compare_app->add_option("--ply", compare->ply,
                          "write the aligned cloud with its distances as scalar fields (.ply)");

  return {app, [=] {
            if (compare_app->parsed()) return run_compare(*compare);
            if (load_app->parsed()) return run_load(*load);
            if (capture_app->parsed()) return run_capture(*capture);
            return run_simulate(*simulate);
          }};
}

}  // namespace tactile::cli
