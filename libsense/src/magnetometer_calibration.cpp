// The Ceres refinement of the magnetometer ellipsoid fit and its report. The only
// translation unit of libsense that includes Ceres.
#include "tactile/sense/magnetometer_calibration.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "magnetometer_samples.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::sense {
namespace {

// |L^T (x - c)| for L = [[e^l1, 0, 0], [o21, e^l2, 0], [o31, o32, e^l3]] (A = L L^T).
template <typename T>
T ellipsoid_radius(const T& l1, const T& l2, const T& l3, const T* off, const T* centre,
                   const Eigen::Vector3d& x) {
  using std::exp;
  using std::sqrt;
  const T v0 = T(x.x()) - centre[0];
  const T v1 = T(x.y()) - centre[1];
  const T v2 = T(x.z()) - centre[2];
  const T u0 = exp(l1) * v0 + off[0] * v1 + off[1] * v2;
  const T u1 = exp(l2) * v1 + off[2] * v2;
  const T u2 = exp(l3) * v2;
  return sqrt(u0 * u0 + u1 * u1 + u2 * u2);
}

// F given: shape = [l1, l2, l3, o21, o31, o32].
struct GivenFieldResidual {
  Eigen::Vector3d x;
  double field;
  template <typename T>
  bool operator()(const T* shape, const T* centre, T* residual) const {
    residual[0] = ellipsoid_radius(shape[0], shape[1], shape[2], shape + 3, centre, x) - T(field);
    return true;
  }
};

// F estimated with det W = 1: shape = [l1, l2, o21, o31, o32], l3 = -l1 - l2.
struct EstimatedFieldResidual {
  Eigen::Vector3d x;
  template <typename T>
  bool operator()(const T* shape, const T* field, const T* centre, T* residual) const {
    residual[0] =
        ellipsoid_radius(shape[0], shape[1], -shape[0] - shape[1], shape + 2, centre, x) - field[0];
    return true;
  }
};

// Hard iron only: |x - c| - radius.
struct SphereResidual {
  Eigen::Vector3d x;
  template <typename T>
  bool operator()(const T* centre, const T* radius, T* residual) const {
    using std::sqrt;
    const T v0 = T(x.x()) - centre[0];
    const T v1 = T(x.y()) - centre[1];
    const T v2 = T(x.z()) - centre[2];
    residual[0] = sqrt(v0 * v0 + v1 * v1 + v2 * v2) - radius[0];
    return true;
  }
};

// Parameters of the fit in the scaled coordinates (x = (m - mean) / scale).
struct ScaledParameters {
  double log_diag[3] = {0, 0, 0};
  double off[3] = {0, 0, 0};  // o21, o31, o32
  double field = 1.0;
  double centre[3] = {0, 0, 0};

  // From a calibration in µT: |W (x - c)| = F / scale with c = (b - mean) / scale.
  ScaledParameters(const MagnetometerCalibration& cal, const detail::ScaledMagSamples& s) {
    const Eigen::Matrix3d a = cal.soft_iron.transpose() * cal.soft_iron;
    const Eigen::Matrix3d l = a.llt().matrixL();
    for (int i = 0; i < 3; ++i) log_diag[i] = std::log(l(i, i));
    off[0] = l(1, 0);
    off[1] = l(2, 0);
    off[2] = l(2, 1);
    field = cal.field / s.scale;
    const Eigen::Vector3d c = (cal.hard_iron - s.mean) / s.scale;
    for (int i = 0; i < 3; ++i) centre[i] = c(i);
  }

  MagnetometerCalibration to_calibration(const detail::ScaledMagSamples& s) const {
    Eigen::Matrix3d l = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i) l(i, i) = std::exp(log_diag[i]);
    l(1, 0) = off[0];
    l(2, 0) = off[1];
    l(2, 1) = off[2];
    MagnetometerCalibration cal;
    cal.soft_iron = detail::spd_sqrt(l * l.transpose());
    cal.hard_iron = s.mean + s.scale * Eigen::Vector3d(centre[0], centre[1], centre[2]);
    cal.field = s.scale * field;
    return cal;
  }
};

// Packs the estimated-field shape block [l1, l2, o21, o31, o32] next to the others.
struct EstimatedShape {
  double v[5];
  explicit EstimatedShape(const ScaledParameters& p)
      : v{p.log_diag[0], p.log_diag[1], p.off[0], p.off[1], p.off[2]} {}
  void store(ScaledParameters& p) const {
    p.log_diag[0] = v[0];
    p.log_diag[1] = v[1];
    p.log_diag[2] = -v[0] - v[1];
    p.off[0] = v[2];
    p.off[1] = v[3];
    p.off[2] = v[4];
  }
};

double jacobian_condition(ceres::Problem& problem) {
  ceres::Problem::EvaluateOptions eval;
  eval.apply_loss_function = false;  // the geometry of the fit, not the loss' weights
  ceres::CRSMatrix crs;
  problem.Evaluate(eval, nullptr, nullptr, nullptr, &crs);
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) j(r, crs.cols[k]) = crs.values[k];
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(j).singularValues();
  const double smallest = sv(sv.size() - 1);
  return smallest > 0.0 ? sv(0) / smallest : std::numeric_limits<double>::infinity();
}

// RMS of |m| - reference and the relative spread std(|m|) / mean(|m|).
ceres::Solver::Summary solve(ceres::Problem& problem, const MagnetometerFitOptions& options) {
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_QR;
  solver.max_num_iterations = options.max_iterations;
  // Tight tolerances: exact samples must give the parameters to 1e-8 and better.
  solver.function_tolerance = 1e-15;
  solver.gradient_tolerance = 1e-15;
  solver.parameter_tolerance = 1e-15;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  solver.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return summary;
}

// Two passes: a fit good to 1e-9 has to show a spread of 1e-11, not rounding noise.
void magnitude_spread(const std::vector<double>& norms, double reference, double& rms,
                      double& spread) {
  const double count = static_cast<double>(norms.size());
  double mean = 0.0;
  for (double n : norms) mean += n;
  mean /= count;
  double dev = 0.0, var = 0.0;
  for (double n : norms) {
    dev += (n - reference) * (n - reference);
    var += (n - mean) * (n - mean);
  }
  rms = std::sqrt(dev / count);
  spread = std::sqrt(var / count) / mean;
}

// A refinement's result. The Jacobian's condition is computed inside each refinement, while
// the parameter blocks the Ceres problem points to (the refinement's locals) still exist.
struct Refinement {
  MagnetometerCalibration calibration;
  ceres::Solver::Summary summary;
  double jacobian_condition = 0.0;
};

// The hard-iron-only refinement (options.fit_soft_iron == false), in µT.
Refinement refine_sphere(const MagnetometerCalibration& start, const detail::ScaledMagSamples& s,
                         const MagnetometerFitOptions& options) {
  ceres::Problem problem;
  Refinement result;
  double centre[3], radius;
  const Eigen::Vector3d c0 = (start.hard_iron - s.mean) / s.scale;
  for (int i = 0; i < 3; ++i) centre[i] = c0(i);
  radius = start.field / (s.scale * start.soft_iron(0, 0));
  for (const Eigen::Vector3d& x : s.x) {
    ceres::LossFunction* loss =
        options.huber_scale > 0.0 ? new ceres::HuberLoss(options.huber_scale / s.scale) : nullptr;
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<SphereResidual, 1, 3, 1>(new SphereResidual{x}), loss,
        centre, &radius);
  }
  result.summary = solve(problem, options);
  result.jacobian_condition = jacobian_condition(problem);
  MagnetometerCalibration& cal = result.calibration;
  cal.hard_iron = s.mean + s.scale * Eigen::Vector3d(centre[0], centre[1], centre[2]);
  const bool given = options.field_magnitude == FieldMagnitude::given;
  cal.field = given ? options.field : s.scale * radius;
  cal.soft_iron = Eigen::Matrix3d::Identity() * (given ? options.field / (s.scale * radius) : 1.0);
  return result;
}

// The ellipsoid refinement (parametrisation in magnetometer_calibration.hpp).
Refinement refine_ellipsoid(const MagnetometerCalibration& start, const detail::ScaledMagSamples& s,
                            const MagnetometerFitOptions& options) {
  ceres::Problem problem;
  Refinement result;
  ScaledParameters p(start, s);
  EstimatedShape estimated_shape(p);
  const bool given = options.field_magnitude == FieldMagnitude::given;
  for (const Eigen::Vector3d& x : s.x) {
    // The problem owns the loss functions it is given, one per residual block.
    ceres::LossFunction* loss =
        options.huber_scale > 0.0 ? new ceres::HuberLoss(options.huber_scale / s.scale) : nullptr;
    if (given) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GivenFieldResidual, 1, 6, 3>(
                                   new GivenFieldResidual{x, p.field}),
                               loss, p.log_diag, p.centre);
    } else {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<EstimatedFieldResidual, 1, 5, 1, 3>(
                                   new EstimatedFieldResidual{x}),
                               loss, estimated_shape.v, &p.field, p.centre);
    }
  }
  result.summary = solve(problem, options);
  result.jacobian_condition = jacobian_condition(problem);
  if (!given) estimated_shape.store(p);
  result.calibration = p.to_calibration(s);
  return result;
}

}  // namespace

MagnetometerFitReport fit_magnetometer_calibration(const std::vector<Eigen::Vector3d>& samples,
                                                   const MagnetometerFitOptions& options,
                                                   const std::string& where) {
  const detail::ScaledMagSamples s = detail::checked_scaled_samples(samples, options, where);
  MagnetometerFitReport report;
  report.samples = samples.size();
  report.sample_spread = s.spread;
  report.initial = detail::algebraic_fit(s, options, &report.initial_is_sphere);

  const Refinement refined = options.fit_soft_iron ? refine_ellipsoid(report.initial, s, options)
                                                   : refine_sphere(report.initial, s, options);
  report.calibration = refined.calibration;
  report.iterations = static_cast<int>(refined.summary.iterations.size()) - 1;
  report.converged = refined.summary.termination_type == ceres::CONVERGENCE;
  report.jacobian_condition = refined.jacobian_condition;
  if (!(report.jacobian_condition <= options.max_condition)) {
    std::ostringstream reason;
    reason.precision(3);
    reason << "the samples do not determine the "
           << (options.fit_soft_iron ? "ellipsoid" : "sphere") << " (Jacobian condition "
           << report.jacobian_condition << " > " << options.max_condition << ", fitted field "
           << report.calibration.field << " µT); turn the sensor through more orientations"
           << (options.fit_soft_iron ? " or fit the hard iron only" : "");
    throw InputError(where, reason.str());
  }

  std::vector<double> raw, calibrated;
  raw.reserve(samples.size());
  calibrated.reserve(samples.size());
  double raw_mean = 0.0;
  for (const Eigen::Vector3d& m : samples) {
    raw.push_back(m.norm());
    raw_mean += raw.back();
    calibrated.push_back(report.calibration.apply(m).norm());
  }
  raw_mean /= static_cast<double>(samples.size());
  magnitude_spread(raw, raw_mean, report.rms_before, report.spread_before);
  magnitude_spread(calibrated, report.calibration.field, report.rms_after, report.spread_after);
  return report;
}

MagnetometerFitReport fit_magnetometer_calibration(const Recording& recording,
                                                   const MagnetometerFitOptions& options,
                                                   const std::string& where) {
  if (!recording.channels.mag) {
    throw InputError(where, "the recording has no magnetometer channel");
  }
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(recording.size());
  for (const SensorFrame& f : recording.frames) samples.push_back(f.mag);
  return fit_magnetometer_calibration(samples, options, where);
}

}  // namespace tactile::sense
