#pragma once
// Markdown tables in the layout of the thesis' Tables 5.1, 5.2 and 5.4 (all six columns)
// and 5.3 (cloud-to-cloud columns only): one row per compared pair, "mean ± std" in mm.
#include <string>
#include <vector>

#include "tactile/eval/distance_stats.hpp"

namespace tactile::eval {

struct ThesisTableRow {
  std::string name;  // first column: surface or object
  DistanceStats c2m;
  DistanceStats c2m_signed;
  DistanceStats c2c;
  DistanceStats c2c_x;
  DistanceStats c2c_y;
  DistanceStats c2c_z;
};

enum class ThesisTableLayout {
  Full,       // Tables 5.1, 5.2, 5.4: Unsigned C/M, Signed C/M, C/C, C/C (X), (Y), (Z)
  CloudOnly,  // Table 5.3: C/C, C/C (X), (Y), (Z)
};

// "full", "cloud" <-> ThesisTableLayout. The parser throws InputError(where, "unknown table
// layout 'X' (valid: full, cloud)").
ThesisTableLayout parse_thesis_table_layout(const std::string& name,
                                            const std::string& where = "--layout");
const char* to_string(ThesisTableLayout layout);
std::vector<std::string> thesis_table_layout_names();

// `first_column` heads the name column ("Surfaces", "Objects"); `decimals` digits after
// the point in every cell.
std::string thesis_table_markdown(const std::vector<ThesisTableRow>& rows, ThesisTableLayout layout,
                                  const std::string& first_column = "Surfaces", int decimals = 3);

}  // namespace tactile::eval
