#include "tactile/eval/fit_table.hpp"

#include <cstdio>

namespace tactile::eval {
namespace {

std::string number(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::string chi2(const ChiSquared& c) {
  char text[96];
  std::snprintf(text, sizeof text, "%.2f (%d dof)", c.value, c.degrees_of_freedom);
  return text;
}

}  // namespace

std::string fit_table_markdown(const std::vector<FitTableRow>& rows,
                               const std::string& first_column, int decimals) {
  std::string out = "| " + first_column +
                    " | Metric | n | Gauss μ (mm) | Gauss σ (mm) | Gauss χ² | Weibull k | "
                    "Weibull λ (mm) | Weibull shift (mm) | Weibull χ² |\n"
                    "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const FitTableRow& r : rows) {
    const GaussianFit& g = r.fits.gaussian;
    const WeibullFit& w = r.fits.weibull;
    out += "| " + r.name + " | " + r.metric + " | " + std::to_string(r.fits.count) + " | " +
           number(g.mean, decimals) + " | " + number(g.std, decimals) + " | " + chi2(g.chi2) +
           " | " + number(w.shape, decimals) + " | " + number(w.scale, decimals) + " | " +
           number(w.shift, decimals) + " | " + chi2(w.chi2) + " |\n";
  }
  return out;
}

}  // namespace tactile::eval
