#include "tactile/sense/probing_contacts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "tactile/geom/error.hpp"
#include "tactile/geom/quaternion.hpp"
#include "tactile/sense/contact_flags.hpp"
#include "tactile/sense/orientation.hpp"

namespace tactile::sense {
namespace {

constexpr double kDegree = M_PI / 180.0;

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The first frame of the vertical descent that ends in contact c: walking back from the
// first contact frame while the contact point stays within `tolerance_mm` of where it
// touched (in x, y). Before it the arm was crossing over from the previous point, and that
// change of posture alone moves the joint efforts (a transit of the whole area in the
// active order tripped the test below on 30 of 99 contacts of surface 5, doc/probing.md).
std::size_t descent_begin(const Recording& r, const ProbeCycle& c,
                          const ContactPointKinematics& kinematics, double tolerance_mm) {
  const Eigen::Vector2d touched = kinematics(r.frames[c.contact_begin].joints).head<2>();
  std::size_t begin = c.contact_begin;
  while (begin > c.approach_begin &&
         (kinematics(r.frames[begin - 1].joints).head<2>() - touched).norm() <= tolerance_mm)
    --begin;
  return begin;
}

// Efforts of the free descent (its first half, away from the surface) against those just
// before contact: a jump means a link of the arm met the surface before the module did.
bool arm_touched_first(const Recording& r, const ProbeCycle& c,
                       const ContactPointKinematics& kinematics, const ProbingOptions& o) {
  if (!r.channels.efforts) return false;
  const std::size_t begin = descent_begin(r, c, kinematics, o.descent_xy_tolerance_mm);
  if (c.contact_begin < begin + 4) return false;
  const std::size_t half = begin + (c.contact_begin - begin) / 2;
  Eigen::Vector4d baseline = Eigen::Vector4d::Zero();
  for (std::size_t i = begin; i < half; ++i) baseline += r.frames[i].efforts;
  baseline /= static_cast<double>(half - begin);
  for (std::size_t i = half; i < c.contact_begin; ++i) {
    if ((r.frames[i].efforts - baseline).cwiseAbs().maxCoeff() > o.effort_threshold) return true;
  }
  return false;
}

// Mean of unit quaternions near each other (sign-aligned sum, normalised): the hold's
// orientation from a filter.
Eigen::Quaterniond mean_orientation(const std::vector<Eigen::Quaterniond>& q, std::size_t begin,
                                    std::size_t end) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  for (std::size_t i = begin; i < end; ++i) {
    const Eigen::Vector4d v = q[i].coeffs();
    sum += v.dot(q[begin].coeffs()) < 0.0 ? -v : v;
  }
  Eigen::Quaterniond mean;
  mean.coeffs() = sum.normalized();
  return mean;
}

CycleReport locate_contact(const Recording& r, const ProbeCycle& c,
                           const ContactPointKinematics& kinematics, const ProbingOptions& o,
                           const std::vector<Eigen::Quaterniond>& filtered) {
  CycleReport report;
  report.cycle = c;
  report.t_contact = r.frames[c.contact_begin].t;
  for (std::size_t i = c.contact_begin; i < c.contact_end; ++i) {
    report.peak_baro = std::max(report.peak_baro, r.frames[i].baro);
  }
  const auto n = static_cast<double>(c.hold_end - c.hold_begin);
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  for (std::size_t i = c.hold_begin; i < c.hold_end; ++i) {
    position += kinematics(r.frames[i].joints);
    acc += r.frames[i].acc;
    yaw += r.frames[i].joints[0];
  }
  position /= n;
  acc /= n;
  yaw /= n;
  double acc_variance = 0.0;
  for (std::size_t i = c.hold_begin; i < c.hold_end; ++i) {
    acc_variance += (r.frames[i].acc - acc).squaredNorm() / n;
  }
  if (!(acc.norm() > 0.0)) {
    throw InputError("recording", "zero accelerometer reading during the hold at t = " +
                                      std::to_string(report.t_contact) + " s");
  }
  geom::Contact& contact = report.contact;
  contact.position = position;
  contact.orientation = filtered.empty() ? module_orientation(acc, yaw)
                                         : mean_orientation(filtered, c.hold_begin, c.hold_end);
  contact.normal = geom::rotate(*contact.orientation, o.sensor_face_normal.normalized());
  report.tilt_deg = angle_between(contact.normal, Eigen::Vector3d::UnitZ()) / kDegree;
  if (!c.stable_hold || std::sqrt(acc_variance) > o.hold_acc_std) contact.flags |= kNoStableHold;
  if (arm_touched_first(r, c, kinematics, o)) contact.flags |= kArmTouchedFirst;
  if (report.tilt_deg > o.max_tilt_deg) contact.flags |= kSteepTilt;
  return report;
}

// Nearest planned point in (x, y); off plan (row -1) beyond the tolerance.
void match_to_plan(CycleReport& report, const GridPlan& plan, double tolerance) {
  double best = INFINITY;
  const GridPoint* nearest = nullptr;
  for (const GridPoint& p : plan.points) {
    const double d = (report.contact.position.head<2>() - p.xy).norm();
    if (d < best) {
      best = d;
      nearest = &p;
    }
  }
  report.plan_distance = best;
  if (nearest == nullptr || best > tolerance * plan.spacing) return;
  report.row = report.contact.row = nearest->row;
  report.col = report.contact.col = nearest->col;
}

// Compares each normal with the mean of its 4-neighbours' normals.
void flag_normal_outliers(std::vector<geom::Contact>& contacts, const GridPlan& plan,
                          double limit_deg) {
  std::vector<const geom::Contact*> at(static_cast<std::size_t>(plan.rows) * plan.cols, nullptr);
  for (const geom::Contact& c : contacts)
    at[static_cast<std::size_t>(c.row) * plan.cols + c.col] = &c;
  std::vector<std::uint32_t> extra(contacts.size(), 0);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const geom::Contact& c = contacts[k];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    const int dr[] = {-1, 1, 0, 0};
    const int dc[] = {0, 0, -1, 1};
    for (int i = 0; i < 4; ++i) {
      const int r = c.row + dr[i];
      const int q = c.col + dc[i];
      if (r < 0 || r >= plan.rows || q < 0 || q >= plan.cols) continue;
      if (const geom::Contact* neighbour = at[static_cast<std::size_t>(r) * plan.cols + q]) {
        sum += neighbour->normal;
      }
    }
    if (!(sum.norm() > 0.0) || angle_between(c.normal, sum) <= limit_deg * kDegree) continue;
    const bool border =
        c.row == 0 || c.col == 0 || c.row == plan.rows - 1 || c.col == plan.cols - 1;
    extra[k] = border ? kTiltAtBorder : kNormalOutlier;
  }
  for (std::size_t k = 0; k < contacts.size(); ++k) contacts[k].flags |= extra[k];
}

}  // namespace

Eigen::Quaterniond module_orientation(const Eigen::Vector3d& mean_acc, double yaw) {
  // Eqs 4.2-4.4 give the base-to-sensor tilt; Eq 4.5-4.6 adds the base yaw.
  const Eigen::Quaterniond tilt = geom::accelerometer_quaternion(mean_acc).conjugate();
  return (geom::yaw_quaternion(yaw) * tilt).normalized();
}

Eigen::Quaterniond module_orientation_from_tool(const Eigen::Matrix3d& tool_rotation) {
  Eigen::Matrix3d sensor;
  sensor.col(2) = -tool_rotation.col(0);
  sensor.col(1) = tool_rotation.col(1);
  sensor.col(0) = sensor.col(1).cross(sensor.col(2));
  return Eigen::Quaterniond(sensor).normalized();
}

ProbingResult extract_contacts(const Recording& recording, const GridPlan& plan,
                               const ContactPointKinematics& kinematics,
                               const ProbingOptions& options) {
  const std::vector<ProbeCycle> cycles = segment_probe_cycles(recording, options.detection);
  if (cycles.empty()) {
    throw InputError("recording", "no contact found: the barometer never reached " +
                                      std::to_string(options.detection.on_threshold) + " counts");
  }
  std::vector<Eigen::Quaterniond> filtered;
  if (options.normal_source == NormalSource::Madgwick) {
    OrientationOptions filter;
    filter.filter = OrientationFilter::Madgwick;
    filter.beta = options.madgwick_beta;
    filter.use_mag = false;  // the magnetic north is not the base frame's x
    filter.per_sample_dt = true;
    filter.q0 =
        module_orientation(recording.frames.front().acc, recording.frames.front().joints[0]);
    filtered = estimate_orientation(recording, filter);
  }
  ProbingResult result;
  std::vector<int> owner(static_cast<std::size_t>(plan.rows) * plan.cols, -1);
  for (const ProbeCycle& cycle : cycles) {
    CycleReport report = locate_contact(recording, cycle, kinematics, options, filtered);
    match_to_plan(report, plan, options.match_tolerance);
    result.cycles.push_back(report);
    if (report.row < 0) continue;
    int& slot = owner[static_cast<std::size_t>(report.row) * plan.cols + report.col];
    if (slot >= 0) result.cycles[static_cast<std::size_t>(slot)].replaced = true;
    slot = static_cast<int>(result.cycles.size() - 1);
  }
  for (const GridPoint& p : plan.points) {
    const int slot = owner[static_cast<std::size_t>(p.row) * plan.cols + p.col];
    if (slot < 0) {
      result.missing.push_back(p);
    } else {
      result.contacts.push_back(result.cycles[static_cast<std::size_t>(slot)].contact);
    }
  }
  flag_normal_outliers(result.contacts, plan, options.neighbour_tilt_deg);
  for (const geom::Contact& c : result.contacts) {
    const int slot = owner[static_cast<std::size_t>(c.row) * plan.cols + c.col];
    result.cycles[static_cast<std::size_t>(slot)].contact.flags = c.flags;
  }
  std::sort(result.contacts.begin(), result.contacts.end(),
            [](const geom::Contact& a, const geom::Contact& b) {
              return a.row != b.row ? a.row < b.row : a.col < b.col;
            });
  return result;
}

}  // namespace tactile::sense
