#include "tactile/eval/thesis_table.hpp"

#include <cstdio>

namespace tactile::eval {
namespace {

std::string cell(const DistanceStats& s, int decimals) {
  if (s.count == 0) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f ± %.*f", decimals, s.mean, decimals, s.std);
  return text;
}

}  // namespace

std::string thesis_table_markdown(const std::vector<ThesisTableRow>& rows, ThesisTableLayout layout,
                                  const std::string& first_column, int decimals) {
  const bool full = layout == ThesisTableLayout::Full;
  std::string out = "| " + first_column + " |";
  if (full) out += " Unsigned C/M (mm) | Signed C/M (mm) |";
  out += " C/C (mm) | C/C (X) (mm) | C/C (Y) (mm) | C/C (Z) (mm) |\n|---|";
  out += full ? "---|---|---|---|---|---|\n" : "---|---|---|---|\n";
  for (const ThesisTableRow& row : rows) {
    out += "| " + row.name + " |";
    if (full) out += " " + cell(row.c2m, decimals) + " | " + cell(row.c2m_signed, decimals) + " |";
    for (const DistanceStats* s : {&row.c2c, &row.c2c_x, &row.c2c_y, &row.c2c_z}) {
      out += " " + cell(*s, decimals) + " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace tactile::eval
