#include "tactile/classify/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "tactile/geom/error.hpp"
#include "tactile/geom/png_io.hpp"
#include "tactile/geom/raster_draw.hpp"

namespace tactile::classify {
namespace {

using geom::Rgb8;
using geom::RgbImage;
using Point = Eigen::Vector2d;

const Rgb8 kBlack{0, 0, 0};
const Rgb8 kGrey{160, 160, 160};
const Rgb8 kTrainColour{30, 110, 180};  // blue
const Rgb8 kValColour{240, 130, 20};    // orange

// Label heights in px of a capital: roughly 21 px per unit of the earlier Hershey scales.
double text_px(double scale) { return 21.0 * scale; }

void text(RgbImage& img, const std::string& s, Point at, double scale = 0.5,
          const Rgb8& colour = kBlack, bool centred = false) {
  geom::draw_text(img, s, at, text_px(scale), colour,
                  centred ? geom::TextAlign::centre : geom::TextAlign::left);
}

std::string format(const char* f, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, f, v);
  return buffer;
}

// A panel's frame in pixels: x, y of the top-left corner, width and height (the frame's
// lines lie on x .. x + width - 1, y .. y + height - 1).
struct Box {
  int x, y, width, height;
};

// One panel of curves: series of (epoch, value), NaNs skipped.
void draw_panel(RgbImage& img, Box box, const std::string& title,
                const std::vector<std::pair<std::vector<double>, Rgb8>>& series, int best_epoch) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  std::size_t epochs = 0;
  for (const auto& s : series) {
    epochs = std::max(epochs, s.first.size());
    for (double v : s.first)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-9) hi = lo + 1.0;
  geom::draw_rect(img, box.x, box.y, box.x + box.width - 1, box.y + box.height - 1, kGrey);
  text(img, title, {box.x + box.width / 2, box.y - 8}, 0.55, kBlack, true);
  text(img, format("%.3g", hi), {box.x - 48, box.y + 12}, 0.4);
  text(img, format("%.3g", lo), {box.x - 48, box.y + box.height}, 0.4);
  text(img, "1", {box.x, box.y + box.height + 16}, 0.4);
  text(img, std::to_string(epochs), {box.x + box.width - 16, box.y + box.height + 16}, 0.4);
  text(img, "epoch", {box.x + box.width / 2, box.y + box.height + 30}, 0.45, kBlack, true);
  const auto to_point = [&](std::size_t i, double v) {
    const double fx = epochs > 1 ? static_cast<double>(i) / static_cast<double>(epochs - 1) : 0.5;
    const double fy = (v - lo) / (hi - lo);
    return Point(box.x + std::lround(fx * box.width),
                 box.y + box.height - std::lround(fy * box.height));
  };
  if (best_epoch >= 1 && epochs > 0) {
    const Point top = to_point(static_cast<std::size_t>(best_epoch - 1), hi);
    geom::draw_line(img, top, {top.x(), box.y + box.height}, kGrey);
  }
  for (const auto& [values, colour] : series) {
    // Runs of finite values are drawn as one stroke each.
    std::vector<Point> run;
    for (std::size_t i = 0; i <= values.size(); ++i) {
      if (i < values.size() && std::isfinite(values[i])) {
        run.push_back(to_point(i, values[i]));
        continue;
      }
      geom::draw_polyline(img, run, colour, 2.0);
      run.clear();
    }
    if (values.size() == 1 && std::isfinite(values[0]))
      geom::fill_circle(img, to_point(0, values[0]), 3.5, colour);
  }
}

}  // namespace

void write_confusion_png(const std::string& path, const ConfusionMatrix& m,
                         const std::string& title) {
  const int n = static_cast<int>(m.classes.size());
  const int cell = 90;
  const int left = 130;
  const int top = 80;
  const int title_width = static_cast<int>(std::ceil(geom::text_width(title, text_px(0.6))));
  RgbImage img(std::max(left + n * cell + 30, title_width + 40), top + n * cell + 60,
               Rgb8{255, 255, 255});
  text(img, title, {img.width() / 2, 28}, 0.6, kBlack, true);
  text(img, "predicted", {left + n * cell / 2, top - 30}, 0.5, kBlack, true);
  for (int r = 0; r < n; ++r) {
    const int row_total = m.counts.row(r).sum();
    text(img, m.classes[static_cast<std::size_t>(r)], {10, top + r * cell + cell / 2 + 5}, 0.5);
    for (int c = 0; c < n; ++c) {
      const double share = row_total > 0 ? static_cast<double>(m.counts(r, c)) / row_total : 0.0;
      // White to dark blue with the row share (recall on the diagonal).
      const Rgb8 fill{static_cast<std::uint8_t>(std::lround(255 - 230 * share)),
                      static_cast<std::uint8_t>(std::lround(255 - 200 * share)), 255};
      const int x = left + c * cell, y = top + r * cell;
      geom::fill_rect(img, x, y, x + cell - 1, y + cell - 1, fill);
      geom::draw_rect(img, x, y, x + cell - 1, y + cell - 1, kGrey);
      const Rgb8 ink = share > 0.55 ? Rgb8{255, 255, 255} : kBlack;
      text(img, std::to_string(m.counts(r, c)), {x + cell / 2, y + cell / 2 - 2}, 0.6, ink, true);
      text(img, format("%.0f%%", 100.0 * share), {x + cell / 2, y + cell / 2 + 20}, 0.45, ink,
           true);
    }
  }
  for (int c = 0; c < n; ++c)
    text(img, m.classes[static_cast<std::size_t>(c)], {left + c * cell + cell / 2, top - 8}, 0.5,
         kBlack, true);
  text(img, "true class (rows); top-1 " + format("%.1f%%", 100.0 * m.accuracy()),
       {img.width() / 2, top + n * cell + 35}, 0.5, kBlack, true);
  geom::write_png(path, img);
}

void write_training_curves_png(const std::string& path, const TrainingHistory& h,
                               const std::string& title) {
  if (h.epochs.empty()) throw InputError(path, "no epochs to plot");
  std::vector<double> train_loss, val_loss, train_acc, val_acc;
  for (const EpochRecord& e : h.epochs) {
    train_loss.push_back(e.train_loss);
    val_loss.push_back(e.val_loss);
    train_acc.push_back(e.train_accuracy);
    val_acc.push_back(e.val_accuracy);
  }
  RgbImage img(900, 420, Rgb8{255, 255, 255});
  text(img, title, {img.width() / 2, 24}, 0.6, kBlack, true);
  draw_panel(img, {70, 70, 360, 280}, "loss (cross-entropy)",
             {{train_loss, kTrainColour}, {val_loss, kValColour}}, h.best_epoch);
  draw_panel(img, {520, 70, 360, 280}, "top-1 accuracy",
             {{train_acc, kTrainColour}, {val_acc, kValColour}}, h.best_epoch);
  text(img, "training", {300, 405}, 0.5, kTrainColour);
  text(img, "validation", {420, 405}, 0.5, kValColour);
  text(img, "| kept epoch " + std::to_string(h.best_epoch), {560, 405}, 0.5, kGrey);
  geom::write_png(path, img);
}

}  // namespace tactile::classify
