// Names of libeval's enums, both ways: what the CLI, the JSON reports and the pipeline's
// configuration accept, parsed in one place.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "tactile/eval/c2m.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/icp.hpp"
#include "tactile/eval/thesis_table.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

template <class Enum, std::size_t N>
using NameTable = std::array<std::pair<Enum, const char*>, N>;

template <class Enum, std::size_t N>
Enum parse_name(const NameTable<Enum, N>& table, const std::string& name, const std::string& what,
                const std::string& where) {
  std::string valid;
  for (const auto& [value, text] : table) {
    if (name == text) return value;
    valid += (valid.empty() ? "" : ", ") + std::string(text);
  }
  throw InputError(where, "unknown " + what + " '" + name + "' (valid: " + valid + ")");
}

template <class Enum, std::size_t N>
const char* name_of(const NameTable<Enum, N>& table, Enum value) {
  for (const auto& [v, text] : table) {
    if (v == value) return text;
  }
  return "unknown";
}

template <class Enum, std::size_t N>
std::vector<std::string> names_of(const NameTable<Enum, N>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.second);
  return out;
}

constexpr NameTable<AlignMethod, 6> kAlignMethods{{{AlignMethod::None, "none"},
                                                   {AlignMethod::Pairs, "pairs"},
                                                   {AlignMethod::Icp, "icp"},
                                                   {AlignMethod::Auto, "auto"},
                                                   {AlignMethod::Best, "best"},
                                                   {AlignMethod::Placement, "placement"}}};
constexpr NameTable<Metric, 7> kMetrics{{{Metric::C2M, "c2m"},
                                         {Metric::C2MSigned, "c2m_signed"},
                                         {Metric::C2C, "c2c"},
                                         {Metric::C2CX, "c2c_x"},
                                         {Metric::C2CY, "c2c_y"},
                                         {Metric::C2CXY, "c2c_xy"},
                                         {Metric::C2CZ, "c2c_z"}}};
constexpr NameTable<SignRule, 2> kSignRules{
    {{SignRule::Robust, "robust"}, {SignRule::CloudCompare, "cloudcompare"}}};
constexpr NameTable<IcpOptions::Kind, 2> kIcpKinds{
    {{IcpOptions::PointToPoint, "point"}, {IcpOptions::PointToPlane, "plane"}}};
constexpr NameTable<IcpOptions::Loss, 3> kIcpLosses{
    {{IcpOptions::L2, "l2"}, {IcpOptions::Huber, "huber"}, {IcpOptions::Tukey, "tukey"}}};
constexpr NameTable<ThesisTableLayout, 2> kLayouts{
    {{ThesisTableLayout::Full, "full"}, {ThesisTableLayout::CloudOnly, "cloud"}}};

}  // namespace

AlignMethod parse_align_method(const std::string& name, const std::string& where) {
  return parse_name(kAlignMethods, name, "alignment method", where);
}
const char* to_string(AlignMethod method) { return name_of(kAlignMethods, method); }
std::vector<std::string> align_method_names() { return names_of(kAlignMethods); }

Metric parse_metric(const std::string& name, const std::string& where) {
  return parse_name(kMetrics, name, "metric", where);
}
const char* to_string(Metric metric) { return name_of(kMetrics, metric); }
const std::vector<Metric>& all_metrics() {
  static const std::vector<Metric> metrics = [] {
    std::vector<Metric> out;
    for (const auto& entry : kMetrics) out.push_back(entry.first);
    return out;
  }();
  return metrics;
}

SignRule parse_sign_rule(const std::string& name, const std::string& where) {
  return parse_name(kSignRules, name, "sign rule", where);
}
const char* to_string(SignRule rule) { return name_of(kSignRules, rule); }
std::vector<std::string> sign_rule_names() { return names_of(kSignRules); }

IcpOptions::Kind parse_icp_kind(const std::string& name, const std::string& where) {
  return parse_name(kIcpKinds, name, "ICP kind", where);
}
const char* to_string(IcpOptions::Kind kind) { return name_of(kIcpKinds, kind); }
std::vector<std::string> icp_kind_names() { return names_of(kIcpKinds); }

IcpOptions::Loss parse_icp_loss(const std::string& name, const std::string& where) {
  return parse_name(kIcpLosses, name, "ICP loss", where);
}
const char* to_string(IcpOptions::Loss loss) { return name_of(kIcpLosses, loss); }
std::vector<std::string> icp_loss_names() { return names_of(kIcpLosses); }

ThesisTableLayout parse_thesis_table_layout(const std::string& name, const std::string& where) {
  return parse_name(kLayouts, name, "table layout", where);
}
const char* to_string(ThesisTableLayout layout) { return name_of(kLayouts, layout); }
std::vector<std::string> thesis_table_layout_names() { return names_of(kLayouts); }

}  // namespace tactile::eval
