// ParamBinder: parameters declared once, bound to the fields of an options
// struct whose initialisers are the defaults.
#include "labecop/params.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "labecop/discretiser.hpp"
#include "labecop/error.hpp"
#include "labecop/registry.hpp"

namespace labecop {
namespace {

enum class Shape { round, square };

struct Inner {
  double scale = 0.5;
  int count = 3;
};

struct Options {
  double c = 1.5;
  int depth = 7;
  std::size_t limit = 11;
  std::uint64_t seed = 42;
  bool flag = true;
  Shape shape = Shape::square;
  bool matched = false;  // a choice bound to a bool
  std::string label = "a";
  std::vector<double> widths = {1.0, 2.0};
  Inner inner{0.25, 9};  // differs from Inner{}: the member's initialiser wins
  int unbound = 5;       // no parameter names it
};

const ParamBinder<Inner>& inner_params() {
  static const ParamBinder<Inner> binder = ParamBinder<Inner>()
                                               .real(&Inner::scale, "inner.scale", "scale", 0.0)
                                               .integer(&Inner::count, "inner.count", "count");
  return binder;
}

const ParamBinder<Options>& options_params() {
  static const ParamBinder<Options> binder =
      ParamBinder<Options>()
          .real(&Options::c, "c", "constant", 0.0, 10.0)
          .integer(&Options::depth, "depth", "depth", 0)
          .integer(&Options::limit, "limit", "limit", 0)
          .integer(&Options::seed, "seed", "seed", 0)
          .boolean(&Options::flag, "flag", "flag")
          .choice(&Options::shape, "shape", {{"round", Shape::round}, {"square", Shape::square}},
                  "shape")
          .choice(&Options::matched, "repeat", {{"matched", true}, {"resample", false}}, "repeat")
          .string(&Options::label, "label", "label")
          .real_list(&Options::widths, "widths", "widths", 1e-9)
          .group(&Options::inner, inner_params());
  return binder;
}

TEST(ParamBinder, TableListsTheBindingsInOrderWithTheStructsDefaults) {
  const ParamTable& t = options_params().table();
  ASSERT_EQ(t.size(), 11u);
  const std::vector<std::string> names = {"c",      "depth",       "limit",      "seed",
                                          "flag",   "shape",       "repeat",     "label",
                                          "widths", "inner.scale", "inner.count"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(t[i].name, names[i]);
  EXPECT_EQ(t[0].type, ParamType::real);
  EXPECT_EQ(std::get<double>(t[0].default_value), 1.5);
  EXPECT_EQ(t[0].min, 0.0);
  EXPECT_EQ(t[0].max, 10.0);
  EXPECT_EQ(t[0].doc, "constant");
  EXPECT_EQ(t[1].type, ParamType::integer);
  EXPECT_EQ(std::get<std::int64_t>(t[1].default_value), 7);
  EXPECT_EQ(t[1].max, static_cast<double>(std::numeric_limits<std::int64_t>::max()));
  EXPECT_EQ(std::get<std::int64_t>(t[2].default_value), 11);
  EXPECT_EQ(std::get<std::int64_t>(t[3].default_value), 42);
  EXPECT_EQ(std::get<bool>(t[4].default_value), true);
  EXPECT_EQ(t[5].type, ParamType::string);
  EXPECT_EQ(std::get<std::string>(t[5].default_value), "square");
  EXPECT_EQ(t[5].choices, (std::vector<std::string>{"round", "square"}));
  EXPECT_EQ(std::get<std::string>(t[6].default_value), "resample");
  EXPECT_EQ(std::get<std::string>(t[7].default_value), "a");
  EXPECT_TRUE(t[7].choices.empty());
  EXPECT_EQ(t[8].type, ParamType::real_list);
  EXPECT_EQ(std::get<std::vector<double>>(t[8].default_value), (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(std::get<double>(t[9].default_value), 0.25);
  EXPECT_EQ(std::get<std::int64_t>(t[10].default_value), 9);
}

TEST(ParamBinder, DefaultsReproduceADefaultConstructedStruct) {
  const Options o = options_params().options(Params{}.resolved(options_params().table(), "t"));
  const Options d;
  EXPECT_EQ(o.c, d.c);
  EXPECT_EQ(o.depth, d.depth);
  EXPECT_EQ(o.limit, d.limit);
  EXPECT_EQ(o.seed, d.seed);
  EXPECT_EQ(o.flag, d.flag);
  EXPECT_EQ(o.shape, d.shape);
  EXPECT_EQ(o.matched, d.matched);
  EXPECT_EQ(o.label, d.label);
  EXPECT_EQ(o.widths, d.widths);
  EXPECT_EQ(o.inner.scale, d.inner.scale);
  EXPECT_EQ(o.inner.count, d.inner.count);
}

TEST(ParamBinder, EveryBoundFieldIsSetFromParams) {
  Params p;
  p.set("c", std::int64_t{3});  // an integer widens to real
  p.set("depth", std::int64_t{12});
  p.set("limit", std::int64_t{1000});
  p.set("seed", std::int64_t{9});
  p.set("flag", false);
  p.set("shape", std::string("round"));
  p.set("repeat", std::string("matched"));
  p.set("label", std::string("xyz"));
  p.set("widths", 4.0);  // a number is a list of one
  p.set("inner.scale", 2.5);
  p.set("inner.count", std::int64_t{-4});
  const Options o = options_params().options(p.resolved(options_params().table(), "t"));
  EXPECT_EQ(o.c, 3.0);
  EXPECT_EQ(o.depth, 12);
  EXPECT_EQ(o.limit, 1000u);
  EXPECT_EQ(o.seed, 9u);
  EXPECT_FALSE(o.flag);
  EXPECT_EQ(o.shape, Shape::round);
  EXPECT_TRUE(o.matched);
  EXPECT_EQ(o.label, "xyz");
  EXPECT_EQ(o.widths, std::vector<double>{4.0});
  EXPECT_EQ(o.inner.scale, 2.5);
  EXPECT_EQ(o.inner.count, -4);
  EXPECT_EQ(o.unbound, 5);
}

TEST(ParamBinder, BoundsAndTypesAreEnforcedByTheTable) {
  const ParamTable& t = options_params().table();
  auto resolve = [&](const std::string& name, ParamValue v) {
    Params p;
    p.set(name, std::move(v));
    return p.resolved(t, "t");
  };
  EXPECT_THROW(resolve("c", 10.5), Error);
  EXPECT_THROW(resolve("c", -1.0), Error);
  EXPECT_NO_THROW(resolve("c", 10.0));
  EXPECT_THROW(resolve("depth", std::int64_t{-1}), Error);
  EXPECT_THROW(resolve("shape", std::string("oval")), Error);
  EXPECT_THROW(resolve("widths", std::vector<double>{1.0, 0.0}), Error);
  EXPECT_THROW(resolve("inner.scale", -0.5), Error);
  EXPECT_THROW(resolve("flag", 1.0), Error);
  EXPECT_THROW(resolve("nope", 1.0), Error);
}

TEST(ParamBinder, IntegersThatDoNotFitTheirFieldAreRejected) {
  const ParamTable& t = options_params().table();
  Params too_big;
  too_big.set("depth", std::int64_t{std::numeric_limits<int>::max()} + 1);
  const Params resolved = too_big.resolved(t, "t");  // the table allows any int64 >= 0
  try {
    (void)options_params().options(resolved);
    FAIL() << "expected Error(config)";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::config);
    EXPECT_NE(std::string(e.what()).find("'depth'"), std::string::npos);
  }
  Params too_small;
  too_small.set("inner.count", std::int64_t{std::numeric_limits<int>::min()} - 1);
  EXPECT_THROW((void)options_params().options(too_small.resolved(t, "t")), Error);
  Params fits;
  fits.set("depth", std::int64_t{std::numeric_limits<int>::max()});
  EXPECT_EQ(options_params().options(fits.resolved(t, "t")).depth, std::numeric_limits<int>::max());
}

struct BadDefault {
  Shape shape = Shape::round;
};

TEST(ParamBinder, ADefaultOutsideTheChoicesIsAProgrammingError) {
  EXPECT_THROW(ParamBinder<BadDefault>().choice(&BadDefault::shape, "shape",
                                                {{"square", Shape::square}}, "doc"),
               std::logic_error);
}

TEST(ParamBinder, DiscretisationGroupKeepsItsNamesAndDefaults) {
  const ParamTable& t = discretisation_params().table();
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].name, "discretisation.kind");
  EXPECT_EQ(std::get<std::string>(t[0].default_value), "grid");
  EXPECT_EQ(t[1].name, "discretisation.width");
  EXPECT_EQ(std::get<std::vector<double>>(t[1].default_value), std::vector<double>{1.0});
  EXPECT_EQ(t[2].name, "discretisation.threshold");
  EXPECT_EQ(std::get<double>(t[2].default_value), 0.1);
}

TEST(ParamBinder, EveryBuiltinSolversDefaultsFitItsOwnSpecs) {
  // A default read from a struct initialiser is not checked against the
  // bounds written next to the binding; this catches a mismatch.
  const Registry registry;
  for (const SolverInfo& info : registry.solvers()) {
    for (const ParamSpec& spec : info.params) {
      EXPECT_TRUE(check_param(spec, spec.default_value).empty())
          << info.name << "." << spec.name << ": the default violates its own spec";
    }
  }
}

}  // namespace
}  // namespace labecop
