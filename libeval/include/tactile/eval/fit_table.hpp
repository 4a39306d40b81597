#pragma once
// Markdown table of fitted distributions (tactile eval --fit --table): one row per pair and
// metric, Gaussian mu, sigma, chi2 and Weibull k, lambda, shift, chi2.
#include <string>
#include <vector>

#include "tactile/eval/distribution_fit.hpp"

namespace tactile::eval {

struct FitTableRow {
  std::string name;    // pair (first column)
  std::string metric;  // c2m, c2m_signed, c2c, ...
  DistributionFits fits;
};

// `decimals` digits after the point for mm values and shapes; chi2 with 2 decimals.
std::string fit_table_markdown(const std::vector<FitTableRow>& rows,
                               const std::string& first_column = "Surfaces", int decimals = 4);

}  // namespace tactile::eval
