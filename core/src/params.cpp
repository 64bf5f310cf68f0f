#include "labecop/params.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "labecop/error.hpp"

namespace labecop {

const char* param_type_name(ParamType type) {
  switch (type) {
    case ParamType::real:
      return "real";
    case ParamType::integer:
      return "integer";
    case ParamType::boolean:
      return "boolean";
    case ParamType::string:
      return "string";
    case ParamType::real_list:
      return "real or list of reals";
  }
  return "?";
}

ParamSpec real_param(std::string name, double def, std::string doc, double min, double max) {
  return {std::move(name), ParamType::real, def, std::move(doc), min, max, {}};
}
ParamSpec int_param(std::string name, std::int64_t def, std::string doc, std::int64_t min,
                    std::int64_t max) {
  return {std::move(name),          ParamType::integer,       def, std::move(doc),
          static_cast<double>(min), static_cast<double>(max), {}};
}
ParamSpec bool_param(std::string name, bool def, std::string doc) {
  return {std::move(name), ParamType::boolean, def, std::move(doc), 0, 0, {}};
}
ParamSpec choice_param(std::string name, std::string def, std::vector<std::string> choices,
                       std::string doc) {
  return {std::move(name),   ParamType::string, std::move(def), std::move(doc), 0, 0,
          std::move(choices)};
}
ParamSpec string_param(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamType::string, std::move(def), std::move(doc), 0, 0, {}};
}
ParamSpec real_list_param(std::string name, std::vector<double> def, std::string doc, double min,
                          double max) {
  return {std::move(name), ParamType::real_list, std::move(def), std::move(doc), min, max, {}};
}

const ParamSpec* find_param(const ParamTable& table, const std::string& name) {
  for (const auto& spec : table)
    if (spec.name == name) return &spec;
  return nullptr;
}

ParamValue coerce_param(const ParamSpec& spec, const ParamValue& value) {
  if (spec.type == ParamType::real) {
    if (auto* i = std::get_if<std::int64_t>(&value)) return static_cast<double>(*i);
  }
  if (spec.type == ParamType::real_list) {
    if (auto* d = std::get_if<double>(&value)) return std::vector<double>{*d};
    if (auto* i = std::get_if<std::int64_t>(&value))
      return std::vector<double>{static_cast<double>(*i)};
  }
  return value;
}

namespace {

std::string bound_text(const ParamSpec& spec, double bound) {
  // Integer specs store their bounds as doubles; the int64 limits mean "unbounded".
  constexpr double kInt64Edge = 9.2e18;
  if (std::isinf(bound) || (spec.type == ParamType::integer && std::abs(bound) >= kInt64Edge))
    return bound > 0 ? "inf" : "-inf";
  if (spec.type == ParamType::integer) return std::to_string(static_cast<std::int64_t>(bound));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", bound);
  return buf;
}

std::string range_text(const ParamSpec& spec) {
  std::string out = "[";
  out += bound_text(spec, spec.min);
  out += ", ";
  out += bound_text(spec, spec.max);
  out += "]";
  return out;
}

bool in_range(const ParamSpec& spec, double x) { return x >= spec.min && x <= spec.max; }

}  // namespace

std::string check_param(const ParamSpec& spec, const ParamValue& raw) {
  const ParamValue value = coerce_param(spec, raw);
  const std::string type_error =
      std::string("'") + spec.name + "' must be a " + param_type_name(spec.type);
  switch (spec.type) {
    case ParamType::real: {
      const double* d = std::get_if<double>(&value);
      if (!d) return type_error;
      if (std::isnan(*d)) return "'" + spec.name + "' is NaN";
      if (!in_range(spec, *d))
        return "'" + spec.name + "' = " + format_param_value(value) + " is outside " +
               range_text(spec);
      return {};
    }
    case ParamType::integer: {
      const std::int64_t* i = std::get_if<std::int64_t>(&value);
      if (!i) return type_error;
      if (!in_range(spec, static_cast<double>(*i)))
        return "'" + spec.name + "' = " + std::to_string(*i) + " is outside " + range_text(spec);
      return {};
    }
    case ParamType::boolean:
      return std::holds_alternative<bool>(value) ? std::string{} : type_error;
    case ParamType::string: {
      const std::string* s = std::get_if<std::string>(&value);
      if (!s) return type_error;
      if (spec.choices.empty()) return {};
      for (const auto& c : spec.choices)
        if (c == *s) return {};
      std::string msg = "'" + spec.name + "' = \"" + *s + "\" is not one of";
      for (const auto& c : spec.choices) msg += " \"" + c + "\"";
      return msg;
    }
    case ParamType::real_list: {
      const auto* v = std::get_if<std::vector<double>>(&value);
      if (!v) return type_error;
      if (v->empty()) return "'" + spec.name + "' must not be empty";
      for (double x : *v)
        if (std::isnan(x) || !in_range(spec, x))
          return "'" + spec.name + "' has an element outside " + range_text(spec);
      return {};
    }
  }
  return {};
}

const ParamValue& Params::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw Error(ErrorCode::not_found, "parameter '" + name + "' is not set");
  return it->second;
}

double Params::real(const std::string& name) const {
  const ParamValue& v = get(name);
  if (auto* d = std::get_if<double>(&v)) return *d;
  if (auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  throw Error(ErrorCode::config, "parameter '" + name + "' is not a number");
}

std::int64_t Params::integer(const std::string& name) const {
  const ParamValue& v = get(name);
  if (auto* i = std::get_if<std::int64_t>(&v)) return *i;
  throw Error(ErrorCode::config, "parameter '" + name + "' is not an integer");
}

bool Params::boolean(const std::string& name) const {
  const ParamValue& v = get(name);
  if (auto* b = std::get_if<bool>(&v)) return *b;
  throw Error(ErrorCode::config, "parameter '" + name + "' is not a boolean");
}

const std::string& Params::string(const std::string& name) const {
  const ParamValue& v = get(name);
  if (auto* s = std::get_if<std::string>(&v)) return *s;
  throw Error(ErrorCode::config, "parameter '" + name + "' is not a string");
}

std::vector<double> Params::real_list(const std::string& name) const {
  const ParamValue& v = get(name);
  if (auto* l = std::get_if<std::vector<double>>(&v)) return *l;
  if (auto* d = std::get_if<double>(&v)) return {*d};
  if (auto* i = std::get_if<std::int64_t>(&v)) return {static_cast<double>(*i)};
  throw Error(ErrorCode::config, "parameter '" + name + "' is not a list of numbers");
}

Params Params::resolved(const ParamTable& table, const std::string& where) const {
  Params out;
  for (const auto& [name, value] : values_) {
    const ParamSpec* spec = find_param(table, name);
    if (!spec) {
      std::vector<std::string> names;
      std::string valid;
      for (const auto& s : table) valid += (valid.empty() ? "" : ", ") + s.name;
      throw Error(ErrorCode::config,
                  "unknown parameter '" + name + "' of " + where + "; valid parameters: " + valid);
    }
    if (std::string why = check_param(*spec, value); !why.empty())
      throw Error(ErrorCode::config, where + ": " + why);
    out.set(name, coerce_param(*spec, value));
  }
  for (const auto& spec : table)
    if (!out.has(spec.name)) out.set(spec.name, spec.default_value);
  return out;
}

std::string format_param_value(const ParamValue& value) {
  struct Visitor {
    std::string operator()(double d) const {
      if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
      // The shortest text that reads back as the same double (0.95, not 0.9499...).
      char buf[64];
      const auto res = std::to_chars(buf, buf + sizeof buf, d);
      std::string s(buf, res.ptr);
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
      return s;
    }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const {
      std::string out = "\"";
      for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      return out + "\"";
    }
    std::string operator()(const std::vector<double>& v) const {
      std::string out = "[";
      for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + (*this)(v[i]);
      return out + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

void throw_param_out_of_field(const std::string& name, std::int64_t value, std::int64_t field_min,
                              std::uint64_t field_max) {
  throw Error(ErrorCode::config, "parameter '" + name + "' = " + std::to_string(value) +
                                     " does not fit its field, which holds [" +
                                     std::to_string(field_min) + ", " + std::to_string(field_max) +
                                     "]");
}

void throw_bad_param_binding(const std::string& name, const std::string& why) {
  throw std::logic_error("parameter '" + name + "' is bound wrongly: " + why);
}

}  // namespace labecop
