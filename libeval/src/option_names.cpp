#include "tactile/eval/option_names.hpp"

#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

[[noreturn]] void reject(const std::string& name, const std::string& where, const char* accepted) {
  throw InputError(where, "'" + name + "' is not one of " + accepted);
}

}  // namespace

SignRule parse_sign_rule(const std::string& name, const std::string& where) {
  if (name == "robust") return SignRule::Robust;
  if (name == "cloudcompare") return SignRule::CloudCompare;
  reject(name, where, "robust, cloudcompare");
}

const char* to_string(SignRule rule) {
  return rule == SignRule::CloudCompare ? "cloudcompare" : "robust";
}

AlignMethod parse_align_method(const std::string& name, const std::string& where) {
  if (name == "none") return AlignMethod::None;
  if (name == "icp") return AlignMethod::Icp;
  if (name == "auto") return AlignMethod::Auto;
  reject(name, where, "none, icp, auto");
}

IcpOptions::Kind parse_icp_kind(const std::string& name, const std::string& where) {
  if (name == "point") return IcpOptions::PointToPoint;
  if (name == "plane") return IcpOptions::PointToPlane;
  reject(name, where, "point, plane");
}

}  // namespace tactile::eval
