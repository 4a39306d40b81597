#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::geom {
namespace {

// Positions along one side: as many as fit at `spacing` inside [margin, length - margin],
// centred. The 1e-9 keeps 200 / 20 at 10 intervals despite rounding.
std::vector<double> centred_positions(double length, double spacing, double margin,
                                      const char* axis) {
  const double usable = length - 2.0 * margin;
  const long intervals =
      usable >= 0.0 ? static_cast<long>(std::floor(usable / spacing + 1e-9)) : -1;
  if (intervals < 1) {
    throw InputError("contact grid", std::string("fewer than 2 contacts fit along ") + axis + " (" +
                                         std::to_string(usable) + " mm at spacing " +
                                         std::to_string(spacing) + " mm)");
  }
  const double start = margin + (usable - double(intervals) * spacing) / 2.0;
  std::vector<double> positions;
  for (long k = 0; k <= intervals; ++k) positions.push_back(start + double(k) * spacing);
  return positions;
}

}  // namespace

ContactGrid sample_contact_grid(const HeightField& field, double spacing_mm, double margin_mm) {
  if (!std::isfinite(spacing_mm) || !(spacing_mm > 0.0)) {
    throw InputError("contact grid", "the spacing must be a positive number of mm");
  }
  if (!std::isfinite(margin_mm) || margin_mm < 0.0) {
    throw InputError("contact grid", "the margin must be a non-negative number of mm");
  }
  const std::vector<double> xs = centred_positions(field.width(), spacing_mm, margin_mm, "x");
  const std::vector<double> ys = centred_positions(field.depth(), spacing_mm, margin_mm, "y");
  std::vector<Contact> contacts;
  contacts.reserve(xs.size() * ys.size());
  for (std::size_t r = 0; r < ys.size(); ++r) {
    for (std::size_t c = 0; c < xs.size(); ++c) {
      Contact contact;
      contact.position = field.point(xs[c], ys[r]);
      contact.normal = field.normal(xs[c], ys[r]);
      contact.row = static_cast<int>(r);
      contact.col = static_cast<int>(c);
      contacts.push_back(contact);
    }
  }
  return ContactGrid(static_cast<int>(ys.size()), static_cast<int>(xs.size()), std::move(contacts));
}

}  // namespace tactile::geom
