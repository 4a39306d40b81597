#include "tactile/rl/pressure_control_env.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>

#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"
#include "tactile/geom/mesh_query.hpp"
#include "tactile/geom/patch_grid.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/rl/time_limit.hpp"
#include "tactile/sense/probing_contacts.hpp"
#include "tactile/sense/probing_simulator.hpp"

namespace tactile::rl {

// Eq 4.26 / Figure 4.18.
double pressure_reward(double baro) {
  if (!(baro >= 0.0) || baro > 350.0) return 0.0;
  if (baro <= 150.0) return baro / 150.0;
  if (baro <= 250.0) return 1.0;
  return 3.5 - baro / 100.0;
}

bool pressure_terminal(double baro) { return !(baro > 0.0 && baro < 350.0); }

// The pitch whose tool axis (cos p h - sin p z, h the arm's heading) is closest to -normal.
double aligning_pitch(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                      const sense::OmxGeometry& arm) {
  Eigen::Vector3d heading(point.x() - arm.joint1_x_mm, point.y(), 0.0);
  if (heading.norm() < 1e-9) return M_PI_2;
  heading.normalize();
  return std::atan2(normal.z(), -normal.dot(heading));
}

PressureSurfaceOptions PressureSurfaceOptions::defaults() {
  PressureSurfaceOptions o;
  o.module.rings = 4;  // 60 samples: settle_disk stays a few µs per step
  return o;
}

namespace {

// One waypoint at `point` with the estimate's unit `normal`, aligned as far as the arm
// allows, with the true footprint under the face; nullopt when the action range is not
// reachable with one pitch or the face is not wholly over the truth.
std::optional<PressureWaypoint> aligned_waypoint(
    const Eigen::Vector3d& point, const Eigen::Vector3d& normal, const sense::OpenManipulatorX& arm,
    const geom::MeshQuery& query, const std::vector<sense::FootprintSample>& footprint,
    const PressureSurfaceOptions& options) {
  PressureWaypoint w;
  w.point = point;
  w.normal = normal;
  sense::IkResult ik;
  try {
    ik = arm.inverse(w.point, aligning_pitch(w.point, w.normal, arm.geometry()));
    // The whole action range must be reachable with the same pitch.
    arm.inverse(w.point + 6.0 * w.normal, ik.pitch, sense::IkOptions{sense::Elbow::up, false});
    arm.inverse(w.point - 6.0 * w.normal, ik.pitch, sense::IkOptions{sense::Elbow::up, false});
  } catch (const InputError&) {
    return std::nullopt;
  }
  w.pitch_rad = ik.pitch;
  w.module_axes = sense::module_axes(arm.forward(ik.joints));
  w.axis_along_normal = w.module_axes.col(2).dot(w.normal);
  w.residual_tilt_rad = std::acos(std::clamp(w.axis_along_normal, -1.0, 1.0));
  sense::ModulePose pose;
  pose.centre = w.point;
  pose.axes = w.module_axes;
  w.profile = sense::cast_footprint(query, pose, footprint, options.module.cast_height_mm);
  const bool whole_face_supported = std::all_of(w.profile.height.begin(), w.profile.height.end(),
                                                [](double h) { return std::isfinite(h); });
  if (options.require_whole_face ? !whole_face_supported : !std::isfinite(w.profile.max_height())) {
    return std::nullopt;
  }
  w.true_gap_mm = -w.profile.max_height();
  return w;
}

// Grid coordinate s in [inset, cells - inset] split into cell index and local parameter.
std::pair<int, double> cell_of(double s, int cells) {
  const int i = std::clamp(static_cast<int>(std::floor(s)), 0, cells - 1);
  return {i, s - i};
}

}  // namespace

PressureSurface::PressureSurface(const geom::Mesh& truth, const PressureSurfaceOptions& options)
    : options_(options) {
  options.module.validate();
  sense::GridPlan plan = sense::centred_grid_plan(truth, options.probing_spacing_mm);
  plan.module_offset = options.module_offset_mm;
  sense::ProbingSimulationOptions probing;
  probing.seed = options.probing_seed;
  probing.arm = options.arm;
  const sense::ProbingSimulation session = sense::simulate_probing(truth, plan, probing);
  // The real-data path (as `tactile reconstruct --recording`): contacts from the recording.
  sense::OmxGeometry geometry = options.arm;
  geometry.module_offset_mm = session.plan.module_offset;
  const sense::OpenManipulatorX arm(geometry);
  const sense::ProbingResult probed =
      sense::extract_contacts(session.recording, session.plan,
                              [&arm](const Eigen::Vector4d& q) { return arm.forward(q).position; });
  geom::PatchGridOptions grid_options;
  grid_options.method = geom::parse_patch_method(options.patch_method);
  const geom::PatchGrid patches(geom::assemble_contact_grid(probed.contacts, "probed contacts"),
                                grid_options);

  const geom::MeshQuery query(truth);
  const std::vector<sense::FootprintSample> footprint =
      sense::disk_footprint(options.module.radius_mm, options.module.rings);
  std::mt19937_64 rng(options.waypoint_seed);
  std::uniform_real_distribution<double> along_rows(options.inset, patches.rows() - options.inset);
  std::uniform_real_distribution<double> along_cols(options.inset, patches.cols() - options.inset);
  for (int attempt = 0;
       attempt < 4 * options.waypoints && static_cast<int>(waypoints_.size()) < options.waypoints;
       ++attempt) {
    const auto [r, a] = cell_of(along_rows(rng), patches.rows());
    const auto [c, b] = cell_of(along_cols(rng), patches.cols());
    const geom::PatchGrid::Sample s = patches.sample(r, c, a, b);
    std::optional<PressureWaypoint> w =
        aligned_waypoint(s.point, s.normal.normalized(), arm, query, footprint, options);
    if (!w) continue;
    waypoints_.push_back(std::move(*w));
  }
  if (waypoints_.size() < 10) {
    throw InputError("pressure surface",
                     "only " + std::to_string(waypoints_.size()) +
                         " reachable waypoints with the whole face on the surface");
  }
}

std::shared_ptr<const PressureSurface> PressureSurface::reference(const std::string& name,
                                                                  PressureSurfaceOptions options) {
  const geom::Mesh truth = sense::place_on_table(geom::make_reference_surface(name));
  return std::make_shared<const PressureSurface>(truth, options);
}

std::shared_ptr<const PressureSurface> PressureSurface::from_mesh_file(
    const std::string& path, PressureSurfaceOptions options) {
  const geom::Mesh truth = sense::place_on_table(geom::read_mesh(path));
  return std::make_shared<const PressureSurface>(truth, options);
}

std::shared_ptr<const PressureSurface> PressureSurface::from_waypoints(
    const geom::Mesh& truth, const std::vector<Eigen::Vector3d>& points,
    const std::vector<Eigen::Vector3d>& normals, const PressureSurfaceOptions& options,
    std::vector<int>* kept) {
  if (points.size() != normals.size()) {
    throw InputError("pressure surface", "waypoints and normals differ in number");
  }
  options.module.validate();
  sense::OmxGeometry geometry = options.arm;
  geometry.module_offset_mm = options.module_offset_mm;
  const sense::OpenManipulatorX arm(geometry);
  const geom::MeshQuery query(truth);
  const std::vector<sense::FootprintSample> footprint =
      sense::disk_footprint(options.module.radius_mm, options.module.rings);
  std::shared_ptr<PressureSurface> surface(new PressureSurface());
  surface->options_ = options;
  if (kept) kept->clear();
  for (std::size_t k = 0; k < points.size(); ++k) {
    std::optional<PressureWaypoint> w =
        aligned_waypoint(points[k], normals[k].normalized(), arm, query, footprint, options);
    if (!w) continue;
    surface->waypoints_.push_back(std::move(*w));
    if (kept) kept->push_back(static_cast<int>(k));
  }
  if (surface->waypoints_.empty()) {
    throw InputError("pressure surface", "none of the " + std::to_string(points.size()) +
                                             " waypoints is reachable with the whole face on "
                                             "the surface");
  }
  return surface;
}

double PressureSurface::rms_gap_mm() const {
  double sum = 0.0;
  for (const PressureWaypoint& w : waypoints_) sum += w.true_gap_mm * w.true_gap_mm;
  return std::sqrt(sum / waypoints_.size());
}

namespace {

void check_range(const ParameterRange& r, const char* name, bool non_negative) {
  if (!std::isfinite(r.min) || !std::isfinite(r.max) || r.min > r.max ||
      (non_negative && r.min < 0.0)) {
    throw InputError("pressure env", std::string(name) + " must be a finite range min <= max" +
                                         (non_negative ? " of non-negative numbers" : ""));
  }
}

double draw(std::mt19937_64& rng, const ParameterRange& r) {
  return r.min == r.max ? r.min : std::uniform_real_distribution<double>(r.min, r.max)(rng);
}

}  // namespace

void PressureControlOptions::validate() const {
  if (!(step_mm > 0.0) || !(control_period_s > 0.0)) {
    throw InputError("pressure env", "step_mm and control_period_s must be positive");
  }
  check_range(stiffness_scale, "stiffness_scale", true);
  check_range(baro_gain_scale, "baro_gain_scale", true);
  check_range(baro_noise_counts, "baro_noise_counts", true);
  check_range(baro_drift_counts_per_s, "baro_drift_counts_per_s", true);
  check_range(position_bias_mm, "position_bias_mm", false);
  if (stiffness_scale.min <= 0.0 || baro_gain_scale.min <= 0.0) {
    throw InputError("pressure env", "stiffness and barometer scales must be positive");
  }
  if (latency_min_steps < 1 || latency_max_steps > 10 || latency_min_steps > latency_max_steps) {
    throw InputError("pressure env", "latency must satisfy 1 <= min <= max <= 10 steps");
  }
  if (!(effort_bound_Nm > 0.0) || !(baro_max_counts > baro_min_counts)) {
    throw InputError("pressure env", "observation bounds must be positive and ordered");
  }
  module.validate();
}

namespace {

Box pressure_observation_space(const PressureControlOptions& o) {
  const int n = pressure_observation_size(o);
  Eigen::VectorXd low(n), high(n);
  low.head<8>() << -o.effort_bound_Nm, -o.effort_bound_Nm, -o.effort_bound_Nm, -o.effort_bound_Nm,
      o.baro_min_counts, -1.0, -1.0, -1.0;
  high.head<8>() << o.effort_bound_Nm, o.effort_bound_Nm, o.effort_bound_Nm, o.effort_bound_Nm,
      o.baro_max_counts, 1.0, 1.0, 1.0;
  if (o.observe_command) {
    const double range = o.incremental ? 2.0 : 1.0;  // the incremental command's clamp
    low(kCommand) = -range;
    high(kCommand) = range;
  }
  return Box(low, high);
}

}  // namespace

int pressure_observation_size(const PressureControlOptions& options) {
  return options.observe_command ? kPressureObservationSize : kPressureObservationSize - 1;
}

Obs pressure_observation(const Eigen::Vector4d& efforts, double baro_counts,
                         const Eigen::Matrix3d& tool_rotation, double last_command_mm,
                         const PressureControlOptions& options) {
  Obs obs(pressure_observation_size(options));
  obs.head<4>() = efforts;
  obs(kBaro) = baro_counts;
  obs.segment<3>(kGravityX) = tool_rotation.transpose() * Eigen::Vector3d(0.0, 0.0, -1.0);
  if (options.observe_command) obs(kCommand) = last_command_mm / options.step_mm;
  return obs;
}

void read_trained_env_variant(const std::string& policy_directory,
                              PressureControlOptions& options) {
  const std::filesystem::path path = std::filesystem::path(policy_directory) / "env.json";
  std::ifstream in(path);
  if (!in) return;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    options.incremental = j.value("incremental", false);
    options.observe_command = !j.value("thesis_observation", false);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path.string(), "not valid JSON");
  }
}

PressureControlEnv::PressureControlEnv(std::shared_ptr<const PressureSurface> surface,
                                       const PressureControlOptions& options)
    : surface_(std::move(surface)),
      options_(options),
      observation_space_(pressure_observation_space(options)),
      action_space_(Box::uniform(1, -1.0, 1.0)),
      arm_([&] {
        if (!surface_) throw InputError("pressure env", "no surface");
        sense::OmxGeometry g = surface_->options().arm;
        g.module_offset_mm = surface_->options().module_offset_mm;
        return g;
      }()),
      module_(options.module) {
  options.validate();
}

const PressureWaypoint& PressureControlEnv::waypoint() const {
  if (waypoint_ < 0) throw Error("pressure env", "reset() was not called");
  return surface_->waypoints()[waypoint_];
}

PressureControlEnv::Contact PressureControlEnv::settle(double offset_mm) const {
  const PressureWaypoint& w = waypoint();
  // Moving by offset along N moves the face by offset (z . N) along its own axis; the
  // lateral part (|offset| sin(residual tilt), < 0.5 mm at 5 mm and 6°) is neglected, so
  // the true footprint precomputed at p_i serves every step.
  const sense::FootprintProfile profile = w.profile.advanced(-offset_mm * w.axis_along_normal);
  const sense::DiskSettling s = sense::settle_disk(profile, module_);
  Contact c;
  c.indentation_mm = s.touching ? s.indentation_mm : 0.0;
  c.force_direction = w.module_axes * s.normal;
  c.baro_counts = sense::barometer_response_counts(c.indentation_mm, module_);
  c.support_fraction = s.support_fraction;
  c.contact_offset_mm = s.touching ? s.contact_centre.norm() : 0.0;
  c.normal_lag_rad = s.normal_lag_rad;
  return c;
}

double PressureControlEnv::static_baro_counts(double offset_mm) const {
  return settle(offset_mm + bias_mm_).baro_counts;
}

Obs PressureControlEnv::observe(double offset_mm, const Contact& contact, double indentation_rate) {
  const PressureWaypoint& w = waypoint();
  // Stiff position control: the arm stands where commanded (plus the episode's bias).
  const Eigen::Vector3d position = w.point + w.normal * offset_mm;
  sense::IkOptions ik;
  const Eigen::Vector4d q = arm_.inverse(position, w.pitch_rad, ik).joints;
  const Eigen::Vector3d force =
      sense::contact_force_N(contact.indentation_mm, indentation_rate, module_) *
      contact.force_direction;
  // The recordings' sign (probing_simulator.cpp): what the motors supply to hold still.
  const Eigen::Vector4d efforts = -(arm_.joint_efforts(q, force) + arm_.gravity_efforts(q));
  const double baro = barometer_->read(contact.baro_counts, steps_ * options_.control_period_s);
  return pressure_observation(efforts, baro, arm_.forward(q).rotation, last_command_, options_);
}

std::pair<Obs, Info> PressureControlEnv::reset(std::uint64_t seed) {
  rng_.seed(seed);
  waypoint_ = std::uniform_int_distribution<int>(
      0, static_cast<int>(surface_->waypoints().size()) - 1)(rng_);
  return begin_episode();
}

std::pair<Obs, Info> PressureControlEnv::reset_at(int waypoint, std::uint64_t seed) {
  const int n = static_cast<int>(surface_->waypoints().size());
  if (waypoint < 0 || waypoint >= n) {
    throw InputError("pressure env", "waypoint " + std::to_string(waypoint) +
                                         " out of range (surface has " + std::to_string(n) + ")");
  }
  rng_.seed(seed);
  std::uniform_int_distribution<int>(0, n - 1)(rng_);  // the draw reset(seed) makes
  waypoint_ = waypoint;
  return begin_episode();
}

std::pair<Obs, Info> PressureControlEnv::begin_episode() {
  latency_ = std::uniform_int_distribution<int>(options_.latency_min_steps,
                                                options_.latency_max_steps)(rng_);
  bias_mm_ = draw(rng_, options_.position_bias_mm);
  module_ = options_.module;
  const double stiffness = draw(rng_, options_.stiffness_scale);
  module_.stiffness_N_per_mm *= stiffness;
  module_.damping_Ns_per_mm *= stiffness;
  const double gain = draw(rng_, options_.baro_gain_scale);
  module_.baro_linear_counts_per_mm *= gain;
  module_.baro_quadratic_counts_per_mm2 *= gain;
  sense::BarometerOptions baro;
  baro.noise_std_counts = draw(rng_, options_.baro_noise_counts);
  baro.drift_counts_per_s = draw(rng_, options_.baro_drift_counts_per_s);
  barometer_ = std::make_unique<sense::BarometerSimulator>(baro, rng_());
  // Algorithm 2: the arm stands at p_i (offset 0); commands not yet executed queue up.
  commands_.assign(latency_ - 1, 0.0);
  last_command_ = 0.0;
  steps_ = 0;
  const Contact contact = settle(bias_mm_);
  previous_indentation_ = contact.indentation_mm;
  Info info;
  info.values = {{"waypoint", waypoint_},
                 {"latency", latency_},
                 {"true_baro", contact.baro_counts},
                 {"indentation_mm", contact.indentation_mm},
                 {"offset_mm", 0.0}};
  return {observe(bias_mm_, contact, 0.0), info};
}

StepResult PressureControlEnv::step(const Action& action) {
  if (waypoint_ < 0) throw Error("pressure env", "step() before reset()");
  if (action.size() != 1) {
    throw InputError("pressure env",
                     "action of size " + std::to_string(action.size()) + ", expected 1");
  }
  if (std::isnan(action(0))) throw InputError("pressure env", "action is NaN");
  const double a = std::clamp(action(0), -1.0, 1.0);
  // Eq 4.24: an offset from p_i; the incremental variant moves from the last command and
  // is kept within twice the step range of p_i.
  const double command = options_.incremental
                             ? std::clamp(last_command_ + options_.step_mm * a,
                                          -2.0 * options_.step_mm, 2.0 * options_.step_mm)
                             : options_.step_mm * a;
  last_command_ = command;
  commands_.push_back(command);
  const double executed = commands_.front();
  commands_.pop_front();
  ++steps_;
  const Contact contact = settle(executed + bias_mm_);
  const double rate = (contact.indentation_mm - previous_indentation_) / options_.control_period_s;
  previous_indentation_ = contact.indentation_mm;
  StepResult r;
  r.obs = observe(executed + bias_mm_, contact, rate);
  r.reward = pressure_reward(r.obs(kBaro));
  // Algorithm 3's terminal test judges states the agent produced: while the reading still
  // shows the reset pose (latency 2, first step) it earns its reward but ends nothing,
  // else a waypoint whose estimate lies above the true surface would end the episode
  // before the first command took effect.
  r.terminated = steps_ >= latency_ && pressure_terminal(r.obs(kBaro));
  r.info.values = {{"true_baro", contact.baro_counts},
                   {"indentation_mm", contact.indentation_mm},
                   {"offset_mm", executed},
                   {"stance_offset_mm", executed + bias_mm_},
                   {"contact_nx", contact.force_direction.x()},
                   {"contact_ny", contact.force_direction.y()},
                   {"contact_nz", contact.force_direction.z()},
                   {"support_fraction", contact.support_fraction},
                   {"contact_offset_mm", contact.contact_offset_mm},
                   {"normal_lag_rad", contact.normal_lag_rad}};
  return r;
}

std::unique_ptr<Env> make_pressure_env(std::shared_ptr<const PressureSurface> surface,
                                       const PressureControlOptions& options) {
  return std::make_unique<TimeLimit>(
      std::make_unique<PressureControlEnv>(std::move(surface), options), 50);
}

}  // namespace tactile::rl
