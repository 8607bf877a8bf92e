// SPDX-License-Identifier: MIT
#include "bristle/api/params.h"

#include <cmath>
#include <sstream>

namespace bristle {

std::string_view ParamTypeName(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Real: return "real";
    case ParamType::Text: return "text";
    case ParamType::Table: return "table";
  }
  return "unknown";
}

const ParamValue& Params::Get(std::string_view name) const {
  const auto it = m_values.find(name);
  if (it == m_values.end()) throw ParamError(std::string(name), "parameter '" + std::string(name) + "' is not set");
  return it->second;
}

namespace {
template <class T>
const T& As(const ParamValue& value, std::string_view name, ParamType want) {
  if (const T* typed = std::get_if<T>(&value)) return *typed;
  throw ParamError(std::string(name),
                   "parameter '" + std::string(name) + "' is not of type " + std::string(ParamTypeName(want)));
}

ParamType TypeOf(const ParamValue& value) { return static_cast<ParamType>(value.index()); }

std::string Describe(const ParamSpec& spec) {
  std::ostringstream out;
  out << ParamTypeName(spec.type);
  if (spec.type == ParamType::Int || spec.type == ParamType::Real) {
    out << " in [" << spec.min << ", " << spec.max << "]";
  }
  if (!spec.choices.empty()) {
    out << " (one of";
    for (const auto& choice : spec.choices) out << " '" << choice << "'";
    out << ")";
  }
  return out.str();
}
}  // namespace

bool Params::Bool(std::string_view name) const { return As<bool>(Get(name), name, ParamType::Bool); }
std::int64_t Params::Int(std::string_view name) const { return As<std::int64_t>(Get(name), name, ParamType::Int); }
double Params::Real(std::string_view name) const {
  const ParamValue& value = Get(name);
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return static_cast<double>(*integer);
  return As<double>(value, name, ParamType::Real);
}
const std::string& Params::Text(std::string_view name) const {
  return As<std::string>(Get(name), name, ParamType::Text);
}
const ParamTable& Params::Table(std::string_view name) const {
  return As<ParamTable>(Get(name), name, ParamType::Table);
}

Params ResolveParams(const std::vector<ParamSpec>& specs,
                     const std::map<std::string, ParamValue, std::less<>>& given) {
  Params resolved;
  for (const auto& [name, value] : given) {
    const ParamSpec* spec = nullptr;
    for (const auto& candidate : specs) {
      if (candidate.name == name) spec = &candidate;
    }
    if (spec == nullptr) {
      std::string known;
      for (const auto& candidate : specs) known += (known.empty() ? "" : ", ") + candidate.name;
      throw ParamError(name, "unknown parameter '" + name + "' (known: " + (known.empty() ? "none" : known) + ")");
    }
    ParamValue checked = value;
    const ParamType got = TypeOf(value);
    if (spec->type == ParamType::Real && got == ParamType::Int) {
      checked = static_cast<double>(std::get<std::int64_t>(value));
    } else if (got != spec->type) {
      throw ParamError(name, "parameter '" + name + "' must be " + Describe(*spec) + ", got a " +
                                 std::string(ParamTypeName(got)));
    }
    if (spec->type == ParamType::Int || spec->type == ParamType::Real) {
      const double number = spec->type == ParamType::Int ? static_cast<double>(std::get<std::int64_t>(checked))
                                                         : std::get<double>(checked);
      if (!std::isfinite(number) || number < spec->min || number > spec->max) {
        std::ostringstream message;
        message << "parameter '" << name << "' = " << number << " is out of range: must be " << Describe(*spec);
        throw ParamError(name, message.str());
      }
    }
    if (spec->type == ParamType::Text && !spec->choices.empty()) {
      bool allowed = false;
      for (const auto& choice : spec->choices) allowed = allowed || choice == std::get<std::string>(checked);
      if (!allowed) {
        throw ParamError(name, "parameter '" + name + "' = '" + std::get<std::string>(checked) +
                                   "' is not allowed: must be " + Describe(*spec));
      }
    }
    if (spec->type == ParamType::Table) {
      for (const auto& row : std::get<ParamTable>(checked)) {
        for (const double cell : row) {
          if (!std::isfinite(cell)) throw ParamError(name, "parameter '" + name + "' has a non-finite number");
        }
      }
    }
    resolved.Set(name, std::move(checked));
  }
  for (const auto& spec : specs) {
    if (!resolved.Has(spec.name)) resolved.Set(spec.name, spec.default_value);
  }
  return resolved;
}

}  // namespace bristle
