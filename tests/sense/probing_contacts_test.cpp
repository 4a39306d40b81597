// Contacts from a probing recording synthesised here from a known surface: the arm
// descends vertically over each planned point, the compliant module settles with its face
// normal on the surface normal, holds, and retreats.
#include "tactile/sense/probing_contacts.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tactile/geom/error.hpp"
#include "tactile/geom/quaternion.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/sense/contact_flags.hpp"
#include "tactile/sense/grid_plan.hpp"
#include "tactile/sense/probe_cycles.hpp"

namespace tactile::sense {
namespace {

constexpr double kGravity = 9.80665;

// A stand-in arm for the extraction logic, independent of the OMX: joint 1 is the base
// yaw (as on the OMX), joint 2 the radius and joint 3 the height of the contact point.
Eigen::Vector3d cylindrical_arm(const Eigen::Vector4d& q) {
  return {q[1] * std::cos(q[0]), q[1] * std::sin(q[0]), q[2]};
}

Eigen::Vector4d cylindrical_joints(const Eigen::Vector3d& p) {
  return {std::atan2(p.y(), p.x()), p.head<2>().norm(), p.z(), 0.0};
}

// The accelerometer reading of a module whose face normal (sensor +z) lies on `normal`,
// at base yaw `yaw`, with the sensor frame = Rz(yaw) * shortest tilt (doc/probing.md).
Eigen::Quaterniond orientation_for_normal(const Eigen::Vector3d& normal, double yaw) {
  const Eigen::Vector3d n_local = geom::rotate(geom::yaw_quaternion(-yaw), normal);
  const Eigen::Quaterniond tilt = geom::rotation_between(Eigen::Vector3d::UnitZ(), n_local);
  return geom::yaw_quaternion(yaw) * tilt;  // sensor -> base
}

Eigen::Vector3d acc_for_normal(const Eigen::Vector3d& normal, double yaw) {
  return kGravity *
         geom::rotate(orientation_for_normal(normal, yaw).conjugate(), Eigen::Vector3d::UnitZ());
}

// The body-frame rate that turns each frame's orientation into the next one's, so that
// the gyroscope agrees with the accelerometer (for the Madgwick path).
void fill_gyro(Recording& r, const std::vector<Eigen::Quaterniond>& orientation) {
  for (std::size_t i = 1; i < r.size(); ++i) {
    const Eigen::AngleAxisd step(orientation[i - 1].conjugate() * orientation[i]);
    r.frames[i].gyro = step.angle() * step.axis() / (r.frames[i].t - r.frames[i - 1].t);
  }
}

struct Synthetic {
  Recording recording;
  std::vector<Eigen::Quaterniond> orientation;  // sensor -> base, per frame
  std::vector<geom::Contact> truth;
  GridPlan plan;
};

// One approach/hold/retreat cycle per planned point at 100 Hz; the surface is surface 1
// placed at (x0, y0) so that the yaw varies across the grid.
Synthetic synthesise(int rows, int cols, double spacing) {
  Synthetic s;
  const auto surface = geom::reference_height_field("1");
  const Eigen::Vector2d origin(150.0, -40.0);
  s.plan = GridPlan::regular(rows, cols, origin, {spacing, 0.0}, {0.0, spacing});
  s.recording.channels.baro = true;
  s.recording.channels.joints = true;
  double t = 0.0;
  auto emit = [&](const Eigen::Vector3d& p, const Eigen::Quaterniond& q, double baro) {
    SensorFrame f;
    f.t = t;
    t += 0.01;
    f.acc = kGravity * geom::rotate(q.conjugate(), Eigen::Vector3d::UnitZ());
    s.orientation.push_back(q);
    f.baro = baro;
    f.joints = cylindrical_joints(p);
    s.recording.frames.push_back(f);
  };
  for (const GridPoint& g : s.plan.points) {
    const Eigen::Vector2d local = g.xy - origin + Eigen::Vector2d(10.0, 10.0);
    const double z = surface->height(local.x(), local.y());
    const Eigen::Vector2d grad = surface->gradient(local.x(), local.y());
    const Eigen::Vector3d normal = Eigen::Vector3d(-grad.x(), -grad.y(), 1.0).normalized();
    const Eigen::Vector3d contact(g.xy.x(), g.xy.y(), z);
    const double yaw = std::atan2(contact.y(), contact.x());
    const Eigen::Quaterniond up = orientation_for_normal(Eigen::Vector3d::UnitZ(), yaw);
    for (int i = 0; i < 40; ++i) emit(contact + Eigen::Vector3d(0, 0, 30.0 - 0.75 * i), up, 0.0);
    for (int i = 0; i < 10; ++i) emit(contact, up, 20.0 * i);  // settling, baro rises
    for (int i = 0; i < 50; ++i) emit(contact, orientation_for_normal(normal, yaw), 200.0);
    for (int i = 0; i < 40; ++i) emit(contact + Eigen::Vector3d(0, 0, 0.75 * i), up, 0.0);
    geom::Contact c;
    c.position = contact;
    c.normal = normal;
    c.row = g.row;
    c.col = g.col;
    s.truth.push_back(c);
  }
  fill_gyro(s.recording, s.orientation);
  return s;
}

TEST(ProbingContacts, RecoversKnownContactsExactlyWithoutNoise) {
  const Synthetic s = synthesise(3, 4, 20.0);
  const ProbingResult result = extract_contacts(s.recording, s.plan, cylindrical_arm);
  ASSERT_EQ(result.contacts.size(), s.truth.size());
  EXPECT_TRUE(result.missing.empty());
  for (std::size_t k = 0; k < s.truth.size(); ++k) {
    const geom::Contact& got = result.contacts[k];
    EXPECT_EQ(got.row, s.truth[k].row);
    EXPECT_EQ(got.col, s.truth[k].col);
    EXPECT_LT((got.position - s.truth[k].position).norm(), 1e-6);
    const double angle =
        std::atan2(got.normal.cross(s.truth[k].normal).norm(), got.normal.dot(s.truth[k].normal));
    EXPECT_LT(angle, 1e-6) << "contact " << k;
    EXPECT_EQ(got.flags, 0u) << describe_contact_flags(got.flags);
  }
}

TEST(ProbingContacts, MadgwickNormalsAgreeWithTheAccelerometerOnes) {
  const Synthetic s = synthesise(2, 3, 20.0);
  ProbingOptions options;
  options.normal_source = NormalSource::Madgwick;
  options.madgwick_beta = 0.1;
  const ProbingResult result = extract_contacts(s.recording, s.plan, cylindrical_arm, options);
  ASSERT_EQ(result.contacts.size(), s.truth.size());
  for (std::size_t k = 0; k < s.truth.size(); ++k) {
    const Eigen::Vector3d& n = result.contacts[k].normal;
    EXPECT_LT(std::atan2(n.cross(s.truth[k].normal).norm(), n.dot(s.truth[k].normal)), 2e-3);
  }
}

TEST(ProbingContacts, ModuleHangingStraightDownAtZeroYawHasTheBaseFrame) {
  Eigen::Matrix3d tool;  // columns: tool x (down), y (joint axis), z = x × y
  tool.col(0) = -Eigen::Vector3d::UnitZ();
  tool.col(1) = Eigen::Vector3d::UnitY();
  tool.col(2) = tool.col(0).cross(tool.col(1));
  EXPECT_LT(module_orientation_from_tool(tool).angularDistance(Eigen::Quaterniond::Identity()),
            1e-15);
}

TEST(ProbingContacts, SegmentsOneCycleWithHoldPerApproach) {
  const Synthetic s = synthesise(2, 2, 20.0);
  const auto cycles = segment_probe_cycles(s.recording);
  ASSERT_EQ(cycles.size(), 4u);
  for (const ProbeCycle& c : cycles) {
    EXPECT_TRUE(c.stable_hold);
    EXPECT_LE(c.contact_begin, c.hold_begin);
    EXPECT_LE(c.hold_end, c.contact_end);
    EXPECT_GE(c.hold_end - c.hold_begin, 50u);
  }
}

TEST(ProbingContacts, LaterCycleAtTheSameGridPointReplacesTheEarlierOne) {
  Synthetic s = synthesise(2, 2, 20.0);
  // Re-probe point (0, 0) with a different height at the end of the session.
  const Synthetic again = synthesise(2, 2, 20.0);
  const double t_end = s.recording.frames.back().t + 0.01;
  for (std::size_t i = 0; i < 140; ++i) {
    SensorFrame f = again.recording.frames[i];
    f.t += t_end;
    f.joints[2] += 1.0;  // 1 mm higher
    s.recording.frames.push_back(f);
  }
  const ProbingResult result = extract_contacts(s.recording, s.plan, cylindrical_arm);
  ASSERT_EQ(result.cycles.size(), 5u);
  EXPECT_TRUE(result.cycles[0].replaced);
  EXPECT_NEAR(result.contacts[0].position.z(), s.truth[0].position.z() + 1.0, 1e-9);
}

TEST(ProbingContacts, MissingPlannedPointsAreReported) {
  Synthetic s = synthesise(2, 3, 20.0);
  s.recording.frames.resize(s.recording.frames.size() - 140);  // drop the last cycle
  const ProbingResult result = extract_contacts(s.recording, s.plan, cylindrical_arm);
  ASSERT_EQ(result.missing.size(), 1u);
  EXPECT_EQ(result.missing[0].row, 1);
  EXPECT_EQ(result.missing[0].col, 2);
}

TEST(ProbingContacts, FlagsShortHoldsAndSteepTilts) {
  Synthetic s = synthesise(2, 2, 20.0);
  // Cycle 0: the arm creeps during the whole contact, so there is no still phase.
  for (std::size_t i = 40; i < 100; ++i) s.recording.frames[i].joints[1] += 0.01 * (i - 40.0);
  // Cycle 1: the module lies at 70 degrees.
  const Eigen::Vector3d steep(std::sin(70 * M_PI / 180), 0, std::cos(70 * M_PI / 180));
  const double yaw = s.recording.frames[190].joints[0];
  for (std::size_t i = 190; i < 240; ++i) s.recording.frames[i].acc = acc_for_normal(steep, yaw);
  ProbingOptions options;
  options.neighbour_tilt_deg = 90.0;  // look at the two flags under test only
  const ProbingResult result = extract_contacts(s.recording, s.plan, cylindrical_arm, options);
  EXPECT_TRUE(result.cycles[0].contact.flags & kNoStableHold);
  EXPECT_TRUE(result.cycles[1].contact.flags & kSteepTilt);
  EXPECT_NEAR(result.cycles[1].tilt_deg, 70.0, 1e-9);
}

TEST(ProbingContacts, FlagsArmTouchingBeforeTheModule) {
  Synthetic s = synthesise(2, 2, 20.0);
  s.recording.channels.efforts = true;
  for (std::size_t i = 20; i < 40; ++i) s.recording.frames[i].efforts[1] = 0.5;
  const ProbingResult result = extract_contacts(s.recording, s.plan, cylindrical_arm);
  EXPECT_TRUE(result.cycles[0].contact.flags & kArmTouchedFirst);
  EXPECT_FALSE(result.cycles[1].contact.flags & kArmTouchedFirst);
}

// A change of posture while the arm crosses over to the point (here: 10 mm off in x,
// with other efforts) is not the arm touching the surface: the test looks at the vertical
// descent only. The same jump within the descent still flags.
TEST(ProbingContacts, EffortsOfTheTransitDoNotFlagArmTouchingFirst) {
  Synthetic s = synthesise(2, 2, 20.0);
  s.recording.channels.efforts = true;
  for (std::size_t i = 0; i < 15; ++i) {
    s.recording.frames[i].joints[1] += 10.0;  // radius: x + 10 mm at this yaw
    s.recording.frames[i].efforts[2] = 0.5;
  }
  ProbingResult result = extract_contacts(s.recording, s.plan, cylindrical_arm);
  EXPECT_FALSE(result.cycles[0].contact.flags & kArmTouchedFirst);
  // Without the xy offset those frames belong to the descent, and the jump flags.
  for (std::size_t i = 0; i < 15; ++i) s.recording.frames[i].joints[1] -= 10.0;
  result = extract_contacts(s.recording, s.plan, cylindrical_arm);
  EXPECT_TRUE(result.cycles[0].contact.flags & kArmTouchedFirst);
}

TEST(ProbingContacts, RejectsRecordingsWithoutBarometerOrContacts) {
  Synthetic s = synthesise(2, 2, 20.0);
  Recording no_baro = s.recording;
  no_baro.channels.baro = false;
  EXPECT_THROW(extract_contacts(no_baro, s.plan, cylindrical_arm), InputError);
  Recording untouched = s.recording;
  for (SensorFrame& f : untouched.frames) f.baro = 0.0;
  EXPECT_THROW(extract_contacts(untouched, s.plan, cylindrical_arm), InputError);
}

TEST(GridPlan, ParsesRegularAndExplicitPlansAndRejectsHoles) {
  const GridPlan regular = parse_grid_plan(
      R"({"rows":2,"cols":3,"origin_mm":[10,20],"row_step_mm":[20,0],"col_step_mm":[0,20],
          "module_offset_mm":20})",
      "plan.json");
  ASSERT_EQ(regular.points.size(), 6u);
  EXPECT_EQ(regular.points[5].xy, Eigen::Vector2d(30, 60));
  EXPECT_EQ(regular.module_offset, 20.0);
  EXPECT_EQ(regular.spacing, 20.0);
  const GridPlan listed = parse_grid_plan(
      R"({"rows":2,"cols":2,"points":[{"row":0,"col":0,"x":0,"y":0},{"row":0,"col":1,"x":0,"y":20},
          {"row":1,"col":0,"x":20,"y":0},{"row":1,"col":1,"x":20,"y":20}]})",
      "plan.json");
  EXPECT_EQ(listed.points.size(), 4u);
  EXPECT_THROW(parse_grid_plan(R"({"rows":2,"cols":2,"points":[{"row":0,"col":0,"x":0,"y":0}]})",
                               "plan.json"),
               InputError);
  EXPECT_THROW(parse_grid_plan(R"({"rows":1,"cols":2})", "plan.json"), InputError);
  EXPECT_THROW(parse_grid_plan("{rows", "plan.json"), InputError);
}

}  // namespace
}  // namespace tactile::sense
