#pragma once
// How δ* was computed (field.method), and its name in field.h5's `method` attribute: a value
// type with no algorithm behind it, so that readers of field.h5 need not link the field stage.
#include <stdexcept>
#include <string>

namespace isolayer::field {

enum class FieldMethod { Heat, Exact, Height };

// @throw std::invalid_argument for a name other than "heat", "exact" or "height"
inline FieldMethod field_method(const std::string& name) {
  if (name == "heat") return FieldMethod::Heat;
  if (name == "exact") return FieldMethod::Exact;
  if (name == "height") return FieldMethod::Height;
  throw std::invalid_argument("unknown field method " + name);
}

inline std::string field_method_name(FieldMethod m) {
  switch (m) {
    case FieldMethod::Heat: return "heat";
    case FieldMethod::Exact: return "exact";
    case FieldMethod::Height: return "height";
  }
  return "?";
}

}  // namespace isolayer::field
