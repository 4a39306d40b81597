#pragma once
// Private: the analytic height fields of surfaces 1-5 and 3a-3d (doc/surfaces.md).
#include <memory>
#include <string>

#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::geom::detail {

// The height field called `name` ("1".."5", "3a".."3d"), or nullptr for any other name.
std::unique_ptr<HeightField> make_named_height_field(const std::string& name);

}  // namespace tactile::geom::detail
