#include "pipeline_config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <regex>
#include <sstream>

#include "tactile/eval/evaluation.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/patch_grid.hpp"

namespace tactile::cli::pipeline {
namespace {

using nlohmann::json;
using Type = ConfigKey::Type;

ConfigKey key(std::string name, Type type, json full, json quick, std::string help,
              double min = -1e300, double max = 1e300, std::vector<std::string> choices = {}) {
  ConfigKey k;
  k.name = std::move(name);
  k.type = type;
  k.full = std::move(full);
  k.quick = std::move(quick);
  k.help = std::move(help);
  k.min = min;
  k.max = max;
  k.choices = std::move(choices);
  return k;
}

// Lists in one string, checked by a regular expression.
struct ListSyntax {
  const char* regex;
  const char* text;
};
const ListSyntax kSurfaces{"[1-5](,[1-5])*", "comma-separated surface numbers from 1 to 5"};
const ListSyntax kObjects{"(mug|shampoo|comb|aerosol)(,(mug|shampoo|comb|aerosol))*",
                          "comma-separated objects from mug, shampoo, comb, aerosol"};
const ListSyntax kNumbers{"[0-9]+(\\.[0-9]+)?(,[0-9]+(\\.[0-9]+)?)*",
                          "comma-separated non-negative numbers"};

ConfigKey list_key(std::string name, std::string full, std::string quick, std::string help,
                   const ListSyntax& syntax) {
  ConfigKey k =
      key(std::move(name), Type::Text, std::move(full), std::move(quick), std::move(help));
  k.pattern = syntax.regex;
  k.pattern_text = syntax.text;
  return k;
}

std::vector<std::string> with_none(std::vector<std::string> names) {
  names.emplace_back("none");
  return names;
}

std::vector<ConfigKey> make_schema() {
  return {
      key("seed", Type::Integer, 1, 1, "seed of every random generator of the run", 0,
          4294967295.0),
      key("run.threads", Type::Integer, 0, 0,
          "threads of the stages (0: all cores); does not change the results", 0, 1024),
      list_key("surfaces.names", "1,2,3,4,5", "1,2,3,4,5", "thesis surfaces of Table 5.1",
               kSurfaces),
      key("surfaces.resolution_mm", Type::Number, 0.5, 1.0,
          "edge length of the ground-truth meshes (mm)", 0.1, 10),
      key("surfaces.surface2_offset_mm", Type::Number, 20.0, 20.0,
          "module offset on surface 2 (mm; the thesis used 20)", -50, 50),
      key("probing.spacing_mm", Type::Number, 20.0, 20.0, "grid spacing of the probing plan (mm)",
          5, 60),
      key("probing.noise", Type::Text, "default", "default", "sensor imperfections", -1e300, 1e300,
          {"off", "calibrated", "default"}),
      key("reconstruction.method", Type::Text, "hermite", "hermite", "patch method", -1e300, 1e300,
          geom::patch_method_names()),
      key("reconstruction.compare_method", Type::Text, "thesis", "thesis",
          "a second patch method evaluated on the same contacts", -1e300, 1e300,
          with_none(geom::patch_method_names())),
      key("evaluation.points", Type::Integer, 100000, 20000,
          "points sampled on each reconstruction (the truth gets twice as many)", 100, 10000000),
      key("evaluation.align", Type::Text, "placement", "placement",
          "alignment before the distances", -1e300, 1e300,
          // The experiments' --align values (experiment_align_names(), experiment_common.cpp;
          // not linked here: the fuzz target of this file has libeval only).
          {"placement", "oracle", "icp", eval::to_string(eval::AlignMethod::Auto),
           eval::to_string(eval::AlignMethod::Best)}),
      list_key("sensitivity.surfaces", "1,2,3,4,5", "1,3,5", "surfaces of the sensitivity study",
               kSurfaces),
      list_key("sensitivity.spacings_mm", "10,15,20,25,30", "10,15,20,25,30",
               "grid spacings of the sensitivity study (mm)", kNumbers),
      list_key("sensitivity.tilts_deg", "0,1,2,4,8", "0,1,2,4",
               "orientation noise levels of the normals (degrees std)", kNumbers),
      key("kinect.distance_mm", Type::Number, 700.0, 700.0,
          "distance of the simulated Kinect from the surface's centre (mm)", 500, 5000),
      key("kinect.tilt_deg", Type::Number, 0.0, 0.0,
          "tilt of the simulated Kinect from looking straight down (degrees)", 0, 80),
      list_key("objects.names", "mug,shampoo,comb,aerosol", "mug,comb",
               "everyday objects of Table 5.3", kObjects),
      key("rl.iterations", Type::Integer, 100, 20, "PPO updates on the reach task", 1, 100000),
      key("rl.envs", Type::Integer, 4, 1, "parallel copies of the environment", 1, 256),
      key("rl.n_steps", Type::Integer, 2048, 2048, "steps per copy per PPO update", 16, 1000000),
      key("rl.eval_episodes", Type::Integer, 50, 20, "episodes of the saved policy's evaluation", 1,
          100000),
      key("pressure.surface", Type::Text, "3", "3",
          "reference surface of the pressure-control task", -1e300, 1e300,
          {"1", "2", "3", "4", "5"}),
      key("pressure.iterations", Type::Integer, 120, 40,
          "PPO updates of 2048 steps on the pressure task", 1, 100000),
      key("pressure.eval_episodes", Type::Integer, 100, 50,
          "held-out episodes of the policy's and the baselines' evaluation", 1, 100000),
      key("texture.runs", Type::Integer, 20, 3, "training executions per trajectory and texture", 1,
          1000),
      key("texture.val_runs", Type::Integer, 5, 2,
          "validation executions per trajectory and texture", 1, 1000),
      key("texture.test_runs", Type::Integer, 5, 2,
          "test executions per trajectory and texture (the reported accuracies)", 1, 1000),
      key("texture.trajectories", Type::Integer, 3, 1, "trajectories per texture", 1, 20),
      key("texture.hidden", Type::Integer, 64, 16, "LSTM units per layer (thesis: 200)", 1, 1024),
      key("texture.epochs", Type::Integer, 60, 6, "maximum training epochs", 1, 1000),
      key("texture.patience", Type::Integer, 10, 3, "early-stopping patience (epochs)", 1, 1000),
      key("texture.stride", Type::Integer, 50, 100, "frames between training windows", 1, 200),
      key("texture.center", Type::Boolean, true, true,
          "subtract each window's per-channel mean before the LSTM"),
  };
}

std::string type_name(const ConfigKey& k) {
  switch (k.type) {
    case Type::Integer:
      return "an integer";
    case Type::Number:
      return "a number";
    case Type::Boolean:
      return "true or false";
    case Type::Text:
      break;
  }
  if (!k.pattern_text.empty()) return k.pattern_text;
  if (k.choices.empty()) return "a string";
  std::string s = "one of ";
  for (std::size_t i = 0; i < k.choices.size(); ++i) s += (i ? ", " : "") + k.choices[i];
  return s;
}

std::string range_text(const ConfigKey& k) {
  std::ostringstream s;
  s << std::setprecision(12) << " from " << k.min << " to " << k.max;
  return s.str();
}

void check_value(const ConfigKey& k, const json& v, const std::string& where) {
  const std::string what = "key '" + k.name + "' must be " + type_name(k);
  switch (k.type) {
    case Type::Integer:
      if (!v.is_number_integer() || v.get<double>() < k.min || v.get<double>() > k.max) {
        throw InputError(where, what + range_text(k) + ", not " + v.dump());
      }
      return;
    case Type::Number:
      if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < k.min ||
          v.get<double>() > k.max) {
        throw InputError(where, what + range_text(k) + ", not " + v.dump());
      }
      return;
    case Type::Boolean:
      if (!v.is_boolean()) throw InputError(where, what + ", not " + v.dump());
      return;
    case Type::Text:
      if (!v.is_string()) throw InputError(where, what + ", not " + v.dump());
      if (!k.pattern.empty() && !std::regex_match(v.get<std::string>(), std::regex(k.pattern))) {
        throw InputError(where, what + ", not " + v.dump());
      }
      if (k.choices.empty()) return;
      for (const auto& c : k.choices)
        if (v.get<std::string>() == c) return;
      throw InputError(where, what + ", not " + v.dump());
  }
}

const ConfigKey* find_key(const std::string& name) {
  for (const ConfigKey& k : config_schema())
    if (k.name == name) return &k;
  return nullptr;
}

std::string known_keys() {
  std::string s;
  for (const ConfigKey& k : config_schema()) s += (s.empty() ? "" : ", ") + k.name;
  return s;
}

// YAML scalars become JSON numbers, booleans or strings by what they parse as.
json yaml_scalar(const YAML::Node& node) {
  const std::string text = node.Scalar();
  if (node.Tag() == "!") return text;  // quoted
  if (text == "true" || text == "false") return text == "true";
  try {
    std::size_t used = 0;
    const long long i = std::stoll(text, &used);
    if (used == text.size()) return i;
  } catch (...) {
  }
  try {
    std::size_t used = 0;
    const double d = std::stod(text, &used);
    if (used == text.size()) return d;
  } catch (...) {
  }
  return text;
}

void flatten(const YAML::Node& node, const std::string& prefix, json& out,
             const std::string& where) {
  if (node.IsMap()) {
    for (const auto& item : node) {
      const std::string name = item.first.as<std::string>();
      flatten(item.second, prefix.empty() ? name : prefix + "." + name, out, where);
    }
    return;
  }
  if (!node.IsScalar()) {
    throw InputError(where, "key '" + prefix + "' must be a single value, not a list");
  }
  const ConfigKey* k = find_key(prefix);
  out[prefix] = k != nullptr && k->type == Type::Text ? json(node.Scalar()) : yaml_scalar(node);
}

}  // namespace

const std::vector<ConfigKey>& config_schema() {
  static const std::vector<ConfigKey> schema = make_schema();
  return schema;
}

json default_config(bool quick) {
  json config = json::object();
  for (const ConfigKey& k : config_schema()) config[k.name] = quick ? k.quick : k.full;
  return config;
}

void validate_config(const json& config, const std::string& where) {
  for (const auto& [name, value] : config.items()) {
    const ConfigKey* k = find_key(name);
    if (k == nullptr) {
      throw InputError(where, "unknown key '" + name + "' (known keys: " + known_keys() + ")");
    }
    check_value(*k, value, where);
  }
}

json load_config(const std::string& path, bool quick) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open configuration file");
  YAML::Node root;
  try {
    root = YAML::Load(in);  // JSON is read as YAML too
  } catch (const YAML::Exception& e) {
    throw InputError(path, "not valid YAML or JSON: " + std::string(e.what()));
  }
  json overrides = json::object();
  if (!root.IsNull()) {
    if (!root.IsMap()) throw InputError(path, "the configuration must be a map of keys");
    try {
      flatten(root, "", overrides, path);
    } catch (const YAML::Exception& e) {  // e.g. a key that is no scalar (fuzz_pipeline_yaml)
      throw InputError(path, "not a valid configuration: " + std::string(e.what()));
    }
  }
  // Text that is not UTF-8 cannot be written back (JSON, the run's config.yaml): refuse it
  // here with the file's name, not later as an internal error (found by fuzz_pipeline_yaml).
  try {
    (void)overrides.dump();
  } catch (const json::type_error&) {
    throw InputError(path, "a value is not valid UTF-8 text");
  }
  validate_config(overrides, path);
  json config = default_config(quick);
  for (const auto& [name, value] : overrides.items()) config[name] = value;
  return config;
}

std::string config_to_yaml(const json& config) {
  std::ostringstream out;
  out << "# tactile pipeline configuration (every key, with its value in this run)\n";
  std::string section;
  for (const ConfigKey& k : config_schema()) {
    const auto dot = k.name.find('.');
    const std::string group = dot == std::string::npos ? "" : k.name.substr(0, dot);
    const std::string leaf = dot == std::string::npos ? k.name : k.name.substr(dot + 1);
    if (group != section) {
      section = group;
      if (!group.empty()) out << group << ":\n";
    }
    const std::string indent = group.empty() ? "" : "  ";
    out << indent << "# " << k.help << " (" << type_name(k);
    if (k.type == Type::Integer || k.type == Type::Number) out << range_text(k);
    out << ")\n" << indent << leaf << ": " << config.at(k.name).dump() << "\n";
  }
  return out.str();
}

json config_subset(const json& config, const std::vector<std::string>& prefixes) {
  json out = json::object();
  for (const auto& [name, value] : config.items()) {
    for (const std::string& p : prefixes) {
      if (name == p || (p.back() == '.' && name.rfind(p, 0) == 0)) out[name] = value;
    }
  }
  return out;
}

}  // namespace tactile::cli::pipeline
