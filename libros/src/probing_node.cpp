// tactile_probing_node: drives the arm through a grid plan. For each point (serpentine
// order, as sense::simulate_probing) it sends a trajectory_msgs/JointTrajectory goal (hover
// above the point, then the deepest descent, tool straight down) and waits for the sensing
// node's event of that motion; a point without a contact, or whose motion the sensing node
// flags for a silent sensor stream, is tried again (--retries). At the
// end it reconstructs the surface (Hermite patches, libgeom), writes surface.stl,
// contacts.csv and probing.json into --output and publishes the mesh as a
// visualization_msgs/Marker TRIANGLE_LIST (latched), each vertex coloured by its signed
// distance to --truth when a ground truth is given (diverging map), else by the posterior
// std of a GPIS fitted to the same contacts (sequential map): where the surface is wrong, or
// where it is least known. doc/ros.md.
#include <std_msgs/String.h>
#include <trajectory_msgs/JointTrajectory.h>
#include <visualization_msgs/Marker.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>

#include "master_watch.hpp"
#include "ros_common.hpp"
#include "tactile/eval/c2m.hpp"
#include "tactile/eval/heatmap.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/gp_implicit_surface.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/tessellate.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/omx_kinematics.hpp"

using namespace tactile;
using namespace tactile::ros_nodes;

namespace {

struct Options {
  std::string grid;
  std::string output;
  std::string truth;        // optional ground-truth mesh (base frame, mm): colours the marker
  double hover_z = 60.0;    // mm, first trajectory point
  double lowest_z = -10.0;  // mm, the descent's end (the arm stops on contact before)
  int retries = 1;
  int gap_retries = 3;       // more tries for motions a silent sensor stream overlapped
  double timeout_s = 120.0;  // per motion, wall
  double duration_s = 2.0;   // time_from_start of the hover point
};

// What the marker's colours show: one value per vertex and the range of the colour map.
struct VertexColouring {
  std::string what;  // "signed_distance_mm" or "gpis_sigma_mm"
  std::vector<double> values;
  double low = 0.0, high = 0.0;
  bool diverging = false;
};

// Signed distance of each vertex to the truth (robust sign), symmetric range of its largest
// magnitude; or the GPIS posterior std from the contacts over [0, its largest value].
VertexColouring vertex_colouring(const geom::Mesh& mesh, const std::vector<geom::Contact>& contacts,
                                 const std::string& truth_path) {
  VertexColouring c;
  if (!truth_path.empty()) {
    eval::DistanceField field;
    eval::c2m_distances(mesh.vertices, geom::read_mesh(truth_path), eval::C2MOptions{}, field);
    c.what = "signed_distance_mm";
    c.values = field.c2m_signed;
    for (double v : c.values) c.high = std::max(c.high, std::abs(v));
    c.low = -c.high;
    c.diverging = true;
  } else {
    c.what = "gpis_sigma_mm";
    c.values = geom::GpImplicitSurface(contacts).stddevs(mesh.vertices);
    for (double v : c.values) c.high = std::max(c.high, v);
  }
  return c;
}

visualization_msgs::Marker marker(const geom::Mesh& mesh, const VertexColouring& colouring) {
  visualization_msgs::Marker m;
  m.header.frame_id = kBaseFrame;
  m.header.stamp = ros::Time::now();
  m.ns = "tactile";
  m.type = visualization_msgs::Marker::TRIANGLE_LIST;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color.a = 1.0f;
  const double span = colouring.high > colouring.low ? colouring.high - colouring.low : 1.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      geometry_msgs::Point p;
      const Eigen::Vector3d& v = mesh.vertices[t[k]];
      p.x = v.x() * 1e-3;
      p.y = v.y() * 1e-3;
      p.z = v.z() * 1e-3;
      m.points.push_back(p);
      const auto rgb = eval::heatmap_colour(
          (colouring.values[static_cast<std::size_t>(t[k])] - colouring.low) / span,
          colouring.diverging);
      std_msgs::ColorRGBA colour;
      colour.r = static_cast<float>(rgb[0]) / 255.0f;
      colour.g = static_cast<float>(rgb[1]) / 255.0f;
      colour.b = static_cast<float>(rgb[2]) / 255.0f;
      colour.a = 1.0f;
      m.colors.push_back(colour);
    }
  }
  return m;
}

int run(const Options& o) {
  const sense::GridPlan plan = sense::read_grid_plan(o.grid);
  sense::OmxGeometry geometry;
  geometry.module_offset_mm = plan.module_offset;
  const sense::OpenManipulatorX arm(geometry);
  std::map<std::pair<int, int>, Eigen::Vector2d> where;
  for (const auto& p : plan.points) where[{p.row, p.col}] = p.xy;

  wait_for_master();
  ros::NodeHandle nh;
  ros::Publisher goal_pub = nh.advertise<trajectory_msgs::JointTrajectory>(Topics::goal, 10);
  ros::Publisher marker_pub = nh.advertise<visualization_msgs::Marker>(Topics::marker, 1, true);
  std::deque<nlohmann::json> events;
  auto sub = nh.subscribe<std_msgs::String>(Topics::events, 1000, [&](const auto& m) {
    events.push_back(nlohmann::json::parse(m->data));
  });
  const MasterWatch watch(
      nh, {publishing<trajectory_msgs::JointTrajectory>(goal_pub),
           publishing<visualization_msgs::Marker>(marker_pub), subscribing<std_msgs::String>(sub)});
  if (!wait_for([&] { return goal_pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0; },
                o.timeout_s)) {
    throw InputError("ROS", "no robot on " + std::string(Topics::goal) + " or no sensing node on " +
                                Topics::events + " within " + std::to_string(o.timeout_s) + " s");
  }

  nlohmann::json last;  // the latest event
  nlohmann::json visits = nlohmann::json::array();
  std::vector<double> latencies;
  std::vector<double> processing;
  nlohmann::json failures = nlohmann::json::array();
  nlohmann::json sensor_gaps = nlohmann::json::array();
  int motions = 0;
  const double start = wall_seconds();
  for (int r = 0; r < plan.rows; ++r) {
    for (int k = 0; k < plan.cols; ++k) {
      const int c = r % 2 == 0 ? k : plan.cols - 1 - k;
      const Eigen::Vector2d xy = where.at({r, c});
      bool ok = false;
      // Motions flagged for a silent stream are repeated up to --gap-retries times on top of
      // --retries: a silence at a motion's end also flags the next motion, which starts in it.
      int misses = 0, gap_repeats = 0;
      for (int attempt = 0; !ok && misses <= o.retries && ros::ok(); ++attempt) {
        const sense::IkResult hover = arm.inverse({xy.x(), xy.y(), o.hover_z}, M_PI_2);
        const sense::IkResult low = arm.inverse({xy.x(), xy.y(), o.lowest_z}, M_PI_2);
        const double sent = wall_seconds();
        goal_pub.publish(
            joint_trajectory({hover.joints, low.joints}, {o.duration_s, 2.0 * o.duration_s}));
        ++motions;
        if (!wait_for([&] { return !events.empty(); }, o.timeout_s)) {
          throw InputError("ROS", "no contact event from the sensing node within " +
                                      std::to_string(o.timeout_s) + " s of a goal");
        }
        last = events.front();
        events.pop_front();
        for (const auto& j : last.at("contacts")) {
          if (j.at("row") == r && j.at("col") == c) ok = true;
        }
        // A contact found while a stream was silent rests on interpolated or missing data.
        const nlohmann::json gaps = last.value("sensor_gaps", nlohmann::json::array());
        if (!gaps.empty()) {
          ok = false;
          for (const auto& g : gaps) sensor_gaps.push_back(g);
        }
        if (!gaps.empty() && gap_repeats < o.gap_retries) {
          ++gap_repeats;
          ROS_WARN(
              "tactile_probing_node: a sensor stream was silent during the motion to point "
              "(%d, %d); probing it again",
              r, c);
        } else if (!ok) {
          ++misses;
        }
        for (const auto& l : last.at("contact_to_published_s"))
          latencies.push_back(l.get<double>());
        processing.push_back(last.at("processing_s").get<double>());
        visits.push_back({{"row", r},
                          {"col", c},
                          {"attempt", attempt},
                          {"contact", ok},
                          {"motion_status", last.at("motion_status")},
                          {"sensor_gaps", gaps.size()},
                          {"goal_to_event_s", wall_seconds() - sent}});
      }
      if (!ok) failures.push_back({r, c});
    }
  }
  // One entry per silence (a gap overlapping two motions is reported by both events), in
  // its latest state.
  nlohmann::json distinct_gaps = nlohmann::json::array();
  for (auto g = sensor_gaps.rbegin(); g != sensor_gaps.rend(); ++g) {
    const bool seen = std::any_of(distinct_gaps.begin(), distinct_gaps.end(), [&](const auto& d) {
      return d.at("topic") == g->at("topic") && d.at("from") == g->at("from");
    });
    if (!seen) distinct_gaps.insert(distinct_gaps.begin(), *g);
  }
  std::vector<geom::Contact> contacts;
  if (!last.is_null()) {
    for (const auto& j : last.at("contacts")) contacts.push_back(contact_from_json(j));
  }
  std::filesystem::create_directories(o.output);
  const std::filesystem::path dir(o.output);
  if (!contacts.empty()) geom::write_contact_list_csv((dir / "contacts.csv").string(), contacts);
  nlohmann::json report = {
      {"grid", {{"rows", plan.rows}, {"cols", plan.cols}}},
      {"points", plan.points.size()},
      {"contacts", contacts.size()},
      {"motions", motions},
      {"failures", failures},
      {"visits", visits},
      {"contact_to_published_s", latencies},
      {"processing_s", processing},
      {"sensor_gaps", distinct_gaps},
      {"rejected_messages", last.is_null() ? nlohmann::json::object()
                                           : last.value("rejected", nlohmann::json::object())},
      {"wall_s", wall_seconds() - start}};
  const bool complete = contacts.size() == plan.points.size();
  if (complete) {
    const geom::ContactGrid grid = geom::assemble_contact_grid(contacts, "live contacts");
    geom::PatchGridOptions options;
    options.method = geom::PatchMethod::Hermite;
    const geom::PatchGrid patches(grid, options);
    const geom::Mesh mesh = geom::tessellate(patches, geom::TessellationOptions{});
    geom::write_mesh((dir / "surface.stl").string(), mesh);
    const VertexColouring colouring = vertex_colouring(mesh, contacts, o.truth);
    marker_pub.publish(marker(mesh, colouring));
    report["mesh_triangles"] = mesh.triangles.size();
    report["marker_colour"] = {{"by", colouring.what},
                               {"low", colouring.low},
                               {"high", colouring.high},
                               {"map", colouring.diverging ? "diverging" : "sequential"}};
  }
  std::ofstream((dir / "probing.json").string()) << report.dump(2) << "\n";
  if (!complete) {
    throw InputError("probing", std::to_string(failures.size()) +
                                    " grid points without a contact: no reconstruction");
  }
  ros::WallDuration(0.2).sleep();  // let the latched marker go out to present subscribers
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return node_main(
      argc, argv, "tactile_probing_node", "probe a grid plan over ROS and reconstruct",
      [&](CLI::App& app) {
        app.add_option("--grid", o.grid, "grid plan JSON")->required();
        app.add_option("-o,--output", o.output, "output folder")->required();
        app.add_option("--truth", o.truth,
                       "ground-truth mesh (base frame, mm): the marker shows the signed distance "
                       "to it instead of the GPIS sigma");
        app.add_option("--hover-z", o.hover_z, "mm")->capture_default_str();
        app.add_option("--lowest-z", o.lowest_z, "mm")->capture_default_str();
        app.add_option("--retries", o.retries, "tries again per point without a contact")
            ->capture_default_str();
        app.add_option("--gap-retries", o.gap_retries,
                       "and per point whose motion a silent sensor stream overlapped")
            ->check(CLI::NonNegativeNumber)
            ->capture_default_str();
        app.add_option("--timeout", o.timeout_s, "s per motion (wall)")->capture_default_str();
        return [&] { return run(o); };
      });
}
