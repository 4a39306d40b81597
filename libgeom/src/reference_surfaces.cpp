// The catalogue of reference surfaces: names, descriptions, and the dispatch from a name
// to its solid (height fields closed over z = 0, or the objects).
#include "tactile/geom/reference_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "reference_height_fields.hpp"
#include "reference_objects.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/grid_solid.hpp"

namespace tactile::geom {
namespace {

const char* const kWhere = "reference surface";

struct CatalogueEntry {
  const char* name;
  const char* description;
  Mesh (*make_object)(double step);  // nullptr for height fields
};

// Thesis order: Figure 4.12, Figure 4.13, Figure 4.22.
const CatalogueEntry kCatalogue[] = {
    {"1", "surface 1 (Fig 4.12): smooth bump, 80 x 80 mm, top 2..10 mm", nullptr},
    {"2", "surface 2 (Fig 4.12): smooth bowl, 80 x 80 x 20 mm, bottom at 10 mm", nullptr},
    {"3", "surface 3 (Fig 4.12): 1.5-period wave along x, 160 x 50 mm, top 10..25 mm", nullptr},
    {"4", "surface 4 (Fig 4.12): twisted wave, 190 x 40 mm, top 10..25 mm", nullptr},
    {"5", "surface 5 (Fig 4.12): gentle egg crate, 200 x 160 mm, top 6..10 mm", nullptr},
    {"mug", "mug (Fig 4.13): truncated cone, radii 40 (bottom) and 30 (top), height 130 mm",
     &detail::make_mug},
    {"shampoo", "shampoo bottle (Fig 4.13): superellipse prism, 80 x 30 x 110 mm (w x d x h)",
     &detail::make_shampoo_bottle},
    {"comb", "hair comb (Fig 4.13): spine and 11 teeth, 110 x 70 x 50 mm", &detail::make_hair_comb},
    {"aerosol", "aerosol can (Fig 4.13): radius 20 mm, height 150 mm with a domed top",
     &detail::make_aerosol_can},
    {"3a", "surface 3 with ridges at 5 mm pitch, 0.5 mm high (Fig 4.22)", nullptr},
    {"3b", "surface 3 with ridges at 3 mm pitch, 0.5 mm high (Fig 4.22)", nullptr},
    {"3c", "surface 3 with ridges at 2 mm pitch, 0.5 mm high (Fig 4.22)", nullptr},
    {"3d", "surface 3 with hexagonal bumps at 5 mm pitch, 0.5 mm high (Fig 4.22)", nullptr},
};

std::string valid_names() {
  std::string list;
  for (const CatalogueEntry& entry : kCatalogue) {
    if (!list.empty()) list += ", ";
    list += entry.name;
  }
  return list;
}

const CatalogueEntry& find_entry(const std::string& name) {
  const auto it = std::find_if(std::begin(kCatalogue), std::end(kCatalogue),
                               [&name](const CatalogueEntry& e) { return name == e.name; });
  if (it == std::end(kCatalogue)) {
    throw InputError(kWhere, "unknown surface '" + name + "' (valid: " + valid_names() + ")");
  }
  return *it;
}

}  // namespace

std::vector<std::string> reference_surface_names() {
  std::vector<std::string> names;
  for (const CatalogueEntry& entry : kCatalogue) names.emplace_back(entry.name);
  return names;
}

std::string reference_surface_description(const std::string& name) {
  return find_entry(name).description;
}

bool is_height_field_surface(const std::string& name) {
  return find_entry(name).make_object == nullptr;
}

std::unique_ptr<HeightField> reference_height_field(const std::string& name) {
  if (!is_height_field_surface(name)) {
    throw InputError(kWhere, "surface '" + name + "' is an object, not a height field");
  }
  return detail::make_named_height_field(name);
}

Mesh make_reference_surface(const std::string& name, const ReferenceSurfaceOptions& options) {
  const CatalogueEntry& entry = find_entry(name);
  const double step = options.resolution_mm;
  if (!std::isfinite(step) || !(step > 0.0)) {
    throw InputError(kWhere, "the resolution must be a positive number of mm");
  }
  if (entry.make_object != nullptr) return entry.make_object(step);

  const std::unique_ptr<HeightField> field = detail::make_named_height_field(name);
  // At least 8 samples per texture period, so that the mesh resolves the texture.
  const double top_step = std::min(step, field->shortest_period() / 8.0);
  try {
    return close_grid_to_solid(sample_height_field(*field, top_step), Eigen::Vector3d::UnitZ(),
                               0.0);
  } catch (const InputError& e) {
    throw InputError(kWhere, e.reason());
  }
}

}  // namespace tactile::geom
