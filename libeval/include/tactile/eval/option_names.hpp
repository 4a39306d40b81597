#pragma once
// The names the command line and the Python module give libeval's options, parsed in one
// place so that both accept the same words.
#include <string>

#include "tactile/eval/c2m.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/eval/icp.hpp"

namespace tactile::eval {

// "robust" | "cloudcompare". Throws InputError(where, "'X' is not one of robust,
// cloudcompare").
SignRule parse_sign_rule(const std::string& name, const std::string& where = "sign");
const char* to_string(SignRule rule);

// "none" | "icp" | "auto" (point pairs need a file: AlignMethod::Pairs is not parsed here).
AlignMethod parse_align_method(const std::string& name, const std::string& where = "align");

// "point" | "plane".
IcpOptions::Kind parse_icp_kind(const std::string& name, const std::string& where = "kind");

}  // namespace tactile::eval
