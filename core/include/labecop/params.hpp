// Named parameters of solvers and scenarios. Each solver and scenario declares
// its parameters once (name, type, default, range, doc), bound to the field of
// its options struct that holds it (ParamBinder below); that one table drives
// TOML validation, `labecop-cli list`, the C ABI's parameter queries and the docs.
#pragma once

#include <concepts>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace labecop {

enum class ParamType { real, integer, boolean, string, real_list };

const char* param_type_name(ParamType type);

// real_list accepts a single number as a list of one.
using ParamValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>>;

struct ParamSpec {
  std::string name;  // may be dotted for nested tables: "discretisation.width"
  ParamType type = ParamType::real;
  ParamValue default_value = 0.0;
  std::string doc;
  double min = -std::numeric_limits<double>::infinity();  // numeric bounds, inclusive
  double max = std::numeric_limits<double>::infinity();
  std::vector<std::string> choices;  // allowed strings, when non-empty
};

// Builders that keep declaration tables short and readable.
ParamSpec real_param(std::string name, double def, std::string doc,
                     double min = -std::numeric_limits<double>::infinity(),
                     double max = std::numeric_limits<double>::infinity());
ParamSpec int_param(std::string name, std::int64_t def, std::string doc,
                    std::int64_t min = std::numeric_limits<std::int64_t>::min(),
                    std::int64_t max = std::numeric_limits<std::int64_t>::max());
ParamSpec bool_param(std::string name, bool def, std::string doc);
ParamSpec choice_param(std::string name, std::string def, std::vector<std::string> choices,
                       std::string doc);
ParamSpec string_param(std::string name, std::string def, std::string doc);
ParamSpec real_list_param(std::string name, std::vector<double> def, std::string doc,
                          double min = -std::numeric_limits<double>::infinity(),
                          double max = std::numeric_limits<double>::infinity());

using ParamTable = std::vector<ParamSpec>;

// A set of parameter values. Reading a name that is neither set nor declared is
// a programming error and throws; `resolved` fills in the declared defaults.
class Params {
 public:
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, ParamValue>& values() const { return values_; }

  double real(const std::string& name) const;  // integers widen to real
  std::int64_t integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;
  std::vector<double> real_list(const std::string& name) const;  // a number is a list of one

  // This set with every declared default filled in; throws Error(config) on an
  // unknown name, a wrong type or an out-of-range value.
  Params resolved(const ParamTable& table, const std::string& where) const;

 private:
  const ParamValue& get(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

// Checks one value against its spec; returns an empty string when it fits, or
// the reason it does not (used by the TOML loader to cite file:line:column).
std::string check_param(const ParamSpec& spec, const ParamValue& value);

// Converts ints to reals and numbers to lists where the spec asks for it.
ParamValue coerce_param(const ParamSpec& spec, const ParamValue& value);

const ParamSpec* find_param(const ParamTable& table, const std::string& name);

std::string format_param_value(const ParamValue& value);  // TOML/JSON-compatible text

// Thrown by ParamBinder when a resolved integer does not fit the field it is
// bound to (the declared bounds of a parameter may be wider than an `int`).
[[noreturn]] void throw_param_out_of_field(const std::string& name, std::int64_t value,
                                           std::int64_t field_min, std::uint64_t field_max);
// A programming error in a binding: a default that the parameter cannot express.
[[noreturn]] void throw_bad_param_binding(const std::string& name, const std::string& why);

// Declares the parameters of one options struct, each bound to its field, in
// the manner of OMPL's Planner/GenericParam: the default of a parameter is the
// field's value in a default-constructed Options, so the struct's initialisers
// are the one place a default is written. The binder yields the ParamTable
// (validation, `list`, the C ABI) and fills every bound field from resolved
// parameters. Fields that no parameter names keep their initialisers.
//
//   const ParamBinder<PomcpOptions> binder = ParamBinder<PomcpOptions>()
//       .real(&PomcpOptions::c, "c", "UCB1 exploration constant", 0.0)
//       .group(&PomcpOptions::discretisation, discretisation_params());
template <class Options>
class ParamBinder {
 public:
  using Real = std::numeric_limits<double>;
  using Int64 = std::numeric_limits<std::int64_t>;

  ParamBinder& real(double Options::*field, std::string name, std::string doc,
                    double min = -Real::infinity(), double max = Real::infinity()) {
    return bind(
        real_param(std::move(name), 0.0, std::move(doc), min, max),
        [field](const Options& o) { return ParamValue(o.*field); },
        [field](const Params& p, const std::string& n, Options& o) { o.*field = p.real(n); });
  }

  // Any integral field (int, std::size_t, std::uint64_t, ...): the value is
  // range-checked against the field's type when the options are filled.
  template <std::integral Int>
  requires(!std::same_as<Int, bool>) ParamBinder& integer(Int Options::*field, std::string name,
                                                          std::string doc,
                                                          std::int64_t min = Int64::min(),
                                                          std::int64_t max = Int64::max()) {
    const std::string key = name;
    return bind(
        int_param(std::move(name), 0, std::move(doc), min, max),
        [field, key](const Options& o) {
          if (!std::in_range<std::int64_t>(o.*field))
            throw_bad_param_binding(key, "the default does not fit an int64");
          return ParamValue(static_cast<std::int64_t>(o.*field));
        },
        [field](const Params& p, const std::string& n, Options& o) {
          const std::int64_t v = p.integer(n);
          if (!std::in_range<Int>(v))
            throw_param_out_of_field(n, v,
                                     static_cast<std::int64_t>(std::numeric_limits<Int>::min()),
                                     static_cast<std::uint64_t>(std::numeric_limits<Int>::max()));
          o.*field = static_cast<Int>(v);
        });
  }

  ParamBinder& boolean(bool Options::*field, std::string name, std::string doc) {
    return bind(
        bool_param(std::move(name), false, std::move(doc)),
        [field](const Options& o) { return ParamValue(o.*field); },
        [field](const Params& p, const std::string& n, Options& o) { o.*field = p.boolean(n); });
  }

  ParamBinder& string(std::string Options::*field, std::string name, std::string doc) {
    return bind(
        string_param(std::move(name), {}, std::move(doc)),
        [field](const Options& o) { return ParamValue(o.*field); },
        [field](const Params& p, const std::string& n, Options& o) { o.*field = p.string(n); });
  }

  // A string parameter whose allowed words each stand for one value of the
  // field (an enum, or a bool such as "matched"/"resample"), listed in the
  // order `list` shows them. The field's default must be one of the values.
  template <class T>
  ParamBinder& choice(T Options::*field, std::string name,
                      std::vector<std::pair<std::string, T>> words, std::string doc) {
    std::vector<std::string> allowed;
    for (const auto& w : words) allowed.push_back(w.first);
    const std::string key = name;
    return bind(
        choice_param(std::move(name), {}, std::move(allowed), std::move(doc)),
        [field, words, key](const Options& o) {
          for (const auto& [word, value] : words)
            if (value == o.*field) return ParamValue(word);
          throw_bad_param_binding(key, "the default is none of the choices");
        },
        [field, words](const Params& p, const std::string& n, Options& o) {
          const std::string& given = p.string(n);
          for (const auto& [word, value] : words)
            if (word == given) {
              o.*field = value;
              return;
            }
          throw_bad_param_binding(n, "'" + given + "' is none of the choices");
        });
  }

  ParamBinder& real_list(std::vector<double> Options::*field, std::string name, std::string doc,
                         double min = -Real::infinity(), double max = Real::infinity()) {
    return bind(
        real_list_param(std::move(name), {}, std::move(doc), min, max),
        [field](const Options& o) { return ParamValue(o.*field); },
        [field](const Params& p, const std::string& n, Options& o) { o.*field = p.real_list(n); });
  }

  // The parameters of a member struct, declared once by its own binder (e.g.
  // the discretisation.* group of the branching solvers). The names are the
  // sub-binder's as they stand; the defaults are read from this Options' own
  // member, so an Options that initialises the member differently wins.
  template <class Group>
  ParamBinder& group(Group Options::*field, const ParamBinder<Group>& sub) {
    for (std::size_t i = 0; i < sub.table_.size(); ++i) {
      const typename ParamBinder<Group>::Binding& b = sub.bindings_[i];
      bind(
          sub.table_[i], [field, get = b.get](const Options& o) { return get(o.*field); },
          [field, set = b.set](const Params& p, const std::string& n, Options& o) {
            set(p, n, o.*field);
          });
    }
    return *this;
  }

  const ParamTable& table() const { return table_; }

  // Options with every bound field taken from `resolved` (defaults filled in,
  // as Params::resolved leaves them); throws Error(config) for an integer that
  // does not fit its field.
  Options options(const Params& resolved) const {
    Options o{};
    for (std::size_t i = 0; i < table_.size(); ++i) bindings_[i].set(resolved, table_[i].name, o);
    return o;
  }

 private:
  template <class>
  friend class ParamBinder;

  struct Binding {
    std::function<ParamValue(const Options&)> get;
    std::function<void(const Params&, const std::string&, Options&)> set;
  };

  template <class Get, class Set>
  ParamBinder& bind(ParamSpec spec, Get get, Set set) {
    spec.default_value = get(Options{});
    table_.push_back(std::move(spec));
    bindings_.push_back({std::move(get), std::move(set)});
    return *this;
  }

  ParamTable table_;
  std::vector<Binding> bindings_;  // bindings_[i] is the field of table_[i]
};

}  // namespace labecop
