// `tactile make-surface NAME -o FILE.stl`: the ground-truth solids of the thesis
// (doc/surfaces.md), optionally with the exact contact grid of a height-field surface.
#include <cctype>
#include <cstdio>
#include <memory>
#include <ostream>
#include <string>

#include "commands.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"
#include "tactile/geom/stl_io.hpp"

namespace tactile::cli {
namespace {

const char* const kWhere = "make-surface";

struct MakeSurfaceOptions {
  std::string name;
  std::string output;
  std::string contacts;
  double resolution = 1.0;
  double spacing = 20.0;
  double margin = 0.0;
  bool list = false;
};

void print_catalogue() {
  for (const std::string& name : geom::reference_surface_names()) {
    std::printf("%-8s %s\n", name.c_str(), geom::reference_surface_description(name).c_str());
  }
}

// Library input errors are reported as `make-surface: REASON`.
template <typename F>
auto as_command_error(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(kWhere, e.reason());
  }
}

// The fixtures' names name the same surfaces (testdata/surfaces/surface3.stl is surface
// "3"): "surface3" -> "3", "surface3a" -> "3a"; any other name is kept as given.
std::string canonical_surface_name(const std::string& name) {
  const std::string prefix = "surface";
  if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0 &&
      std::isdigit(static_cast<unsigned char>(name[prefix.size()]))) {
    return name.substr(prefix.size());
  }
  return name;
}

int run_make_surface(MakeSurfaceOptions options) {
  options.name = canonical_surface_name(options.name);
  if (options.list) {
    print_catalogue();
    return 0;
  }
  if (options.name.empty()) throw InputError(kWhere, "a surface NAME is required (see --list)");
  if (options.output.empty()) throw InputError(kWhere, "an output file -o FILE.stl is required");
  const bool height_field =
      as_command_error([&] { return geom::is_height_field_surface(options.name); });
  if (!options.contacts.empty() && !height_field) {
    throw InputError(
        kWhere, "--contacts needs a height-field surface (1-5, 3a-3d), not '" + options.name + "'");
  }
  // Everything is computed before the first file is written: bad input leaves no file.
  geom::ReferenceSurfaceOptions surface_options;
  surface_options.resolution_mm = options.resolution;
  const geom::Mesh mesh =
      as_command_error([&] { return geom::make_reference_surface(options.name, surface_options); });
  std::unique_ptr<geom::ContactGrid> contacts;
  if (!options.contacts.empty()) {
    contacts = as_command_error([&] {
      const auto field = geom::reference_height_field(options.name);
      return std::make_unique<geom::ContactGrid>(
          geom::sample_contact_grid(*field, options.spacing, options.margin));
    });
  }
  geom::StagedOutputs outputs;  // both files appear together or not at all
  outputs.stage(options.output, [&](const std::string& tmp) {
    geom::write_stl(tmp, mesh, geom::StlFormat::Binary, "tactile make-surface " + options.name);
  });
  if (contacts) {
    outputs.stage(options.contacts,
                  [&](const std::string& tmp) { geom::write_contacts_csv(tmp, *contacts); });
  }
  outputs.commit();
  return 0;
}

}  // namespace

Command add_make_surface_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "make-surface", "Write a reference surface of the thesis as a closed binary STL (mm)");
  auto options = std::make_shared<MakeSurfaceOptions>();
  app->add_option("name", options->name,
                  "surface name: 1-5, mug, shampoo, comb, aerosol, 3a-3d (also as the fixtures "
                  "name them: surface1-surface5, surface3a-surface3d)");
  app->add_option("-o,--output", options->output, "output STL file (binary, mm)");
  app->add_option("--resolution", options->resolution,
                  "largest sampling step in mm (textures: at least 8 samples per period)")
      ->capture_default_str();
  CLI::Option* contacts = app->add_option(
      "--contacts", options->contacts,
      "also write the exact contact grid (CSV row,col,x,y,z,nx,ny,nz; height fields only)");
  app->add_option("--spacing", options->spacing, "contact spacing in mm")
      ->capture_default_str()
      ->needs(contacts);
  app->add_option("--margin", options->margin, "contact grid inset from the borders in mm")
      ->capture_default_str()
      ->needs(contacts);
  app->add_flag("--list", options->list, "list the surfaces with their dimensions and exit");
  return {app, [options] { return run_make_surface(*options); }};
}

}  // namespace tactile::cli
