// The analytic height fields of the synthetic surfaces. The thesis (Figure 4.12, Section
// 4.3.1) gives only footprints and extreme heights; the formulas are our choice, smooth
// (C-infinity) and documented in doc/surfaces.md.
#include "reference_height_fields.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <utility>
#include <vector>

namespace tactile::geom {

HeightField::~HeightField() = default;

double HeightField::shortest_period() const { return std::numeric_limits<double>::infinity(); }

Eigen::Vector3d HeightField::normal(double x, double y) const {
  const Eigen::Vector2d g = gradient(x, y);
  // 0 - g rather than -g: a flat direction gives +0, not -0, in the contacts CSV.
  return Eigen::Vector3d(0.0 - g.x(), 0.0 - g.y(), 1.0).normalized();
}

Eigen::Vector3d HeightField::point(double x, double y) const {
  return Eigen::Vector3d(x, y, height(x, y));
}

namespace detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Integral over [0, W] x [0, D] of cos(kx (x - x0) + ky (y - y0)), in closed form:
// the real part of exp(-i (kx x0 + ky y0)) * E(kx, W) * E(ky, D), E(k, L) = int_0^L e^{ikt}.
double integral_of_cosine(double kx, double ky, double x0, double y0, double W, double D) {
  const auto E = [](double k, double L) -> std::complex<double> {
    if (k == 0.0) return {L, 0.0};
    return (std::exp(std::complex<double>(0.0, k * L)) - 1.0) / std::complex<double>(0.0, k);
  };
  const std::complex<double> phase = std::exp(std::complex<double>(0.0, -(kx * x0 + ky * y0)));
  return (phase * E(kx, W) * E(ky, D)).real();
}

class RectangularField : public HeightField {
 public:
  RectangularField(double width, double depth) : width_(width), depth_(depth) {}
  double width() const override { return width_; }
  double depth() const override { return depth_; }

 protected:
  double width_;
  double depth_;
};

// Surfaces 1 and 2: f = base + amplitude s(x/W) s(y/D) with s(t) = sin^2(pi t), a bump
// (amplitude > 0) or a bowl (amplitude < 0) that meets the border flat at height `base`.
class SineSquaredBump final : public RectangularField {
 public:
  SineSquaredBump(double width, double depth, double base, double amplitude)
      : RectangularField(width, depth), base_(base), amplitude_(amplitude) {}
  double height(double x, double y) const override {
    return base_ + amplitude_ * s(x / width_) * s(y / depth_);
  }
  Eigen::Vector2d gradient(double x, double y) const override {
    return amplitude_ * Eigen::Vector2d(ds(x / width_) / width_ * s(y / depth_),
                                        s(x / width_) * ds(y / depth_) / depth_);
  }
  // The mean of s over a period is 1/2.
  double volume() const override { return (base_ + amplitude_ / 4.0) * width_ * depth_; }

 private:
  static double s(double t) {
    const double v = std::sin(kPi * t);
    return v * v;
  }
  static double ds(double t) { return kPi * std::sin(2.0 * kPi * t); }
  double base_;
  double amplitude_;
};

// Surface 3: f = mean + amplitude cos(k x), a wave along the long side.
class CosineWaveAlongX final : public RectangularField {
 public:
  CosineWaveAlongX(double width, double depth, double mean, double amplitude, double k)
      : RectangularField(width, depth), mean_(mean), amplitude_(amplitude), k_(k) {}
  double height(double x, double /*y*/) const override {
    return mean_ + amplitude_ * std::cos(k_ * x);
  }
  Eigen::Vector2d gradient(double x, double /*y*/) const override {
    return Eigen::Vector2d(-amplitude_ * k_ * std::sin(k_ * x), 0.0);
  }
  double volume() const override {
    return mean_ * width_ * depth_ +
           amplitude_ * integral_of_cosine(k_, 0.0, 0.0, 0.0, width_, depth_);
  }

 private:
  double mean_;
  double amplitude_;
  double k_;
};

// Surface 4: f = mean + amplitude sin(2 pi x / W) cos(pi y / D), one period along the long
// side whose phase reverses across the short side (a twisted wave).
class TwistedWave final : public RectangularField {
 public:
  TwistedWave(double width, double depth, double mean, double amplitude)
      : RectangularField(width, depth), mean_(mean), amplitude_(amplitude) {}
  double height(double x, double y) const override {
    return mean_ + amplitude_ * std::sin(kx() * x) * std::cos(ky() * y);
  }
  Eigen::Vector2d gradient(double x, double y) const override {
    return amplitude_ * Eigen::Vector2d(kx() * std::cos(kx() * x) * std::cos(ky() * y),
                                        -ky() * std::sin(kx() * x) * std::sin(ky() * y));
  }
  // sin(a) cos(b) = (sin(a + b) + sin(a - b)) / 2 and sin(u) = cos(u - pi/2).
  double volume() const override {
    const double shift = kPi / 2.0;
    const double mixed = 0.5 * (integral_of_cosine(kx(), ky(), shift / kx(), 0.0, width_, depth_) +
                                integral_of_cosine(kx(), -ky(), shift / kx(), 0.0, width_, depth_));
    return mean_ * width_ * depth_ + amplitude_ * mixed;
  }

 private:
  double kx() const { return 2.0 * kPi / width_; }
  double ky() const { return kPi / depth_; }
  double mean_;
  double amplitude_;
};

// Surface 5: f = mean + amplitude cos(2 pi x / Lx) cos(2 pi y / Ly), a gentle egg crate.
class EggCrate final : public RectangularField {
 public:
  EggCrate(double width, double depth, double mean, double amplitude, double period_x,
           double period_y)
      : RectangularField(width, depth),
        mean_(mean),
        amplitude_(amplitude),
        kx_(2.0 * kPi / period_x),
        ky_(2.0 * kPi / period_y) {}
  double height(double x, double y) const override {
    return mean_ + amplitude_ * std::cos(kx_ * x) * std::cos(ky_ * y);
  }
  Eigen::Vector2d gradient(double x, double y) const override {
    return -amplitude_ * Eigen::Vector2d(kx_ * std::sin(kx_ * x) * std::cos(ky_ * y),
                                         ky_ * std::cos(kx_ * x) * std::sin(ky_ * y));
  }
  // cos(a) cos(b) = (cos(a + b) + cos(a - b)) / 2.
  double volume() const override {
    const double mixed = 0.5 * (integral_of_cosine(kx_, ky_, 0.0, 0.0, width_, depth_) +
                                integral_of_cosine(kx_, -ky_, 0.0, 0.0, width_, depth_));
    return mean_ * width_ * depth_ + amplitude_ * mixed;
  }

 private:
  double mean_;
  double amplitude_;
  double kx_;
  double ky_;
};

// A fine texture added on top of a base field (surfaces 3a-3d): f = base + t, with
// 0 <= t <= amplitude, centred on the footprint centre (xc, yc).
class TexturedField final : public HeightField {
 public:
  enum class Pattern { Ridges, HexagonalBumps };

  TexturedField(std::unique_ptr<HeightField> base, Pattern pattern, double pitch, double amplitude)
      : base_(std::move(base)),
        pattern_(pattern),
        pitch_(pitch),
        amplitude_(amplitude),
        xc_(base_->width() / 2.0),
        yc_(base_->depth() / 2.0) {
    // Ridges: t = (a/2) (1 + cos(2 pi (x - xc) / p)), crests (lines x = const) every p.
    // Hexagonal bumps: three plane waves at 120 degrees with |k| = 4 pi / (sqrt(3) p); their
    // sum g lies in [-3/2, 3] and peaks on a triangular lattice of spacing p (rows along x),
    // t = a (g + 3/2) / (9/2).
    if (pattern_ == Pattern::Ridges) {
      waves_ = {Eigen::Vector2d(2.0 * kPi / pitch_, 0.0)};
    } else {
      const double k = 4.0 * kPi / (std::sqrt(3.0) * pitch_);
      const double c = std::sqrt(3.0) / 2.0;
      waves_ = {Eigen::Vector2d(0.0, k), Eigen::Vector2d(-c * k, -0.5 * k),
                Eigen::Vector2d(c * k, -0.5 * k)};
    }
  }
  double width() const override { return base_->width(); }
  double depth() const override { return base_->depth(); }
  double height(double x, double y) const override {
    double sum = 0.0;
    for (const Eigen::Vector2d& k : waves_) sum += std::cos(phase(k, x, y));
    return base_->height(x, y) + weight() * (offset() + sum);
  }
  Eigen::Vector2d gradient(double x, double y) const override {
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& k : waves_) g -= std::sin(phase(k, x, y)) * k;
    return base_->gradient(x, y) + weight() * g;
  }
  double volume() const override {
    double sum = offset() * width() * depth();
    for (const Eigen::Vector2d& k : waves_) {
      sum += integral_of_cosine(k.x(), k.y(), xc_, yc_, width(), depth());
    }
    return base_->volume() + weight() * sum;
  }
  double shortest_period() const override {
    double longest_k = 0.0;
    for (const Eigen::Vector2d& k : waves_) longest_k = std::max(longest_k, k.norm());
    return std::min(base_->shortest_period(), 2.0 * kPi / longest_k);
  }

 private:
  double phase(const Eigen::Vector2d& k, double x, double y) const {
    return k.x() * (x - xc_) + k.y() * (y - yc_);
  }
  // t = weight (offset + sum of cosines) maps the sum's range onto [0, amplitude].
  double offset() const { return pattern_ == Pattern::Ridges ? 1.0 : 1.5; }
  double weight() const { return amplitude_ / (pattern_ == Pattern::Ridges ? 2.0 : 4.5); }

  std::unique_ptr<HeightField> base_;
  Pattern pattern_;
  double pitch_;
  double amplitude_;
  double xc_;
  double yc_;
  std::vector<Eigen::Vector2d> waves_;
};

// Texture amplitude of 3a-3d (mm): the thesis does not give it; 0.5 mm is felt by the
// sensing module and small against the 15 mm wave.
constexpr double kTextureAmplitude = 0.5;

std::unique_ptr<HeightField> make_surface3() {
  // 1.5 periods along x: 25 mm at x = 0, 10 mm at x = 160/3 and x = 160, 25 mm between.
  return std::make_unique<CosineWaveAlongX>(160.0, 50.0, 17.5, 7.5, 3.0 * kPi / 160.0);
}

std::unique_ptr<HeightField> make_textured_surface3(TexturedField::Pattern pattern, double pitch) {
  return std::make_unique<TexturedField>(make_surface3(), pattern, pitch, kTextureAmplitude);
}

}  // namespace

std::unique_ptr<HeightField> make_named_height_field(const std::string& name) {
  using Pattern = TexturedField::Pattern;
  if (name == "1") return std::make_unique<SineSquaredBump>(80.0, 80.0, 2.0, 8.0);
  if (name == "2") return std::make_unique<SineSquaredBump>(80.0, 80.0, 20.0, -10.0);
  if (name == "3") return make_surface3();
  if (name == "4") return std::make_unique<TwistedWave>(190.0, 40.0, 17.5, 7.5);
  if (name == "5") return std::make_unique<EggCrate>(200.0, 160.0, 8.0, 2.0, 100.0, 80.0);
  if (name == "3a") return make_textured_surface3(Pattern::Ridges, 5.0);
  if (name == "3b") return make_textured_surface3(Pattern::Ridges, 3.0);
  if (name == "3c") return make_textured_surface3(Pattern::Ridges, 2.0);
  if (name == "3d") return make_textured_surface3(Pattern::HexagonalBumps, 5.0);
  return nullptr;
}

}  // namespace detail
}  // namespace tactile::geom
