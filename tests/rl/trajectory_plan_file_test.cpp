// The trajectory plan and adjusted-trajectory files (trajectory_plan_file.hpp): a written
// plan reads back, the settled poses of an adjusted trajectory in order, and malformed
// files (a "format" that is no string among them, which once escaped as a JSON type error)
// as one-line InputErrors naming the file.
#include "tactile/rl/trajectory_plan_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "rl_test_dirs.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::rl {
namespace {

std::string put(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

template <class Read>
void expect_error(const Read& read, const std::string& path, const std::string& fragment) {
  try {
    read(path);
    ADD_FAILURE() << path << ": no error; expected one saying '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), path);
    const std::string what = e.what();
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(TrajectoryPlanFile, AWrittenPlanReadsBack) {
  const std::string dir = testing::scratch_dir("plan_round_trip");
  PlannedWaypoint w;
  w.on_estimate.point = {150.0, -5.0, 22.5};
  w.on_estimate.normal = {0.0, 0.6, 0.8};
  w.reachable = true;
  w.joints = {0.1, 0.2, 0.3, 0.4};
  const std::string path = dir + "/plan.json";
  write_trajectory_plan(path, {w, w}, TrajectoryPlanOptions{},
                        R"({"reference": "surface3", "resolution_mm": 0.5})", "{}");
  const TrajectoryPlanFile plan = read_trajectory_plan(path);
  EXPECT_EQ(plan.truth_reference, "surface3");
  EXPECT_EQ(plan.truth_resolution_mm, 0.5);
  ASSERT_EQ(plan.points.size(), 2u);
  EXPECT_EQ(plan.points[1], w.on_estimate.point);
  EXPECT_EQ(plan.normals[0], w.on_estimate.normal);
}

TEST(TrajectoryPlanFile, MalformedPlansAreInputErrors) {
  const std::string dir = testing::scratch_dir("plan_malformed");
  const auto plan = [](const std::string& p) { read_trajectory_plan(p); };
  expect_error(plan, dir + "/none.json", "cannot open the plan file");
  expect_error(plan, put(dir, "a.json", "{not json"), "not valid JSON");
  expect_error(plan, put(dir, "b.json", R"({"format": 5})"), "not a trajectory plan");
  expect_error(plan, put(dir, "c.json", "[1, 2]"), "not a trajectory plan");
  expect_error(plan, put(dir, "d.json", R"({"format": "tactile-trajectory-plan"})"),
               "malformed plan");
  expect_error(plan,
               put(dir, "e.json",
                   R"({"format": "tactile-trajectory-plan", "truth": {},
                       "waypoints": [{"point": [1, 2], "normal": [0, 0, 1]}]})"),
               "not three numbers");
  expect_error(
      plan,
      put(dir, "f.json", R"({"format": "tactile-trajectory-plan", "truth": 3, "waypoints": []})"),
      "malformed plan");
  expect_error(
      plan,
      put(dir, "g.json", R"({"format": "tactile-trajectory-plan", "truth": {}, "waypoints": []})"),
      "no waypoints");
}

TEST(TrajectoryPlanFile, SettledPosesAreTheSuccessfulWaypointsInOrder) {
  const std::string dir = testing::scratch_dir("settled_poses");
  const std::string path = put(dir, "adjusted.json", R"({
    "format": "tactile-trajectory-adjusted",
    "waypoints": [{"success": true, "pose_i": [0.1, 0.2, 0.3, 0.4]},
                  {"success": false, "pose_i": [9, 9, 9, 9]},
                  {"pose_i": [8, 8, 8, 8]},
                  {"success": true, "pose_i": [0.5, 0.6, 0.7, 0.8]}]})");
  const std::vector<Eigen::Vector4d> poses = read_settled_poses(path);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0], Eigen::Vector4d(0.1, 0.2, 0.3, 0.4));
  EXPECT_EQ(poses[1], Eigen::Vector4d(0.5, 0.6, 0.7, 0.8));

  const auto settled = [](const std::string& p) { read_settled_poses(p); };
  expect_error(settled, dir + "/none.json", "cannot open the adjusted trajectory");
  expect_error(settled, put(dir, "a.json", R"({"format": ["x"]})"), "not an adjusted trajectory");
  const std::string head = R"({"format": "tactile-trajectory-adjusted", "waypoints": )";
  expect_error(settled, put(dir, "b.json", head + R"([{"success": 1}]})"),
               "malformed adjusted trajectory");
  expect_error(settled, put(dir, "c.json", head + R"([{"success": true, "pose_i": [1, 2]}]})"),
               "a pose_i is not four joint angles");
  expect_error(settled,
               put(dir, "d.json", head + R"([{"success": true, "pose_i": [1, 2, "3", 4]}]})"),
               "a pose_i is not four joint angles");
  expect_error(settled,
               put(dir, "e.json", head + R"([{"success": true, "pose_i": [1, 2, 3, 4]}]})"),
               "1 settled waypoint(s): a slide needs at least two");
}

}  // namespace
}  // namespace tactile::rl
