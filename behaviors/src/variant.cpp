// SPDX-License-Identifier: MIT
#include "bristle/behaviors/variant.h"

namespace bristle {

ParamSpec VariantParam() {
  return {"variant", ParamType::Text, std::string("robust"), 0, 0, {"literal", "robust"},
          "literal = the paper's rules as written; robust = with the documented noise fixes (each its own parameter)"};
}

bool IsRobust(const Params& params) { return params.Text("variant") == "robust"; }

bool RobustFlag(const Params& params, const std::string& name) { return IsRobust(params) && params.Bool(name); }

double RobustAmount(const Params& params, const std::string& name) {
  return IsRobust(params) ? params.Real(name) : 0.0;
}

}  // namespace bristle
