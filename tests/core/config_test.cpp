#include "labecop/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "labecop/error.hpp"
#include "test_planners.hpp"

using namespace labecop;
namespace fs = std::filesystem;

namespace {

class ConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("labecop_config_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

  ConfigCheck check(const std::string& path, std::vector<Override> overrides = {}) {
    return check_experiment(registry_, ConfigInput{path, std::nullopt, std::move(overrides)},
                            false);
  }

  std::vector<std::string> texts(const ConfigCheck& c) {
    std::vector<std::string> out;
    for (const auto& d : c.diagnostics) out.push_back(d.text());
    return out;
  }

  fs::path dir_;
  Registry registry_ = test_support::test_registry();
};

const char* kValid = R"(
[model]
scenario = "light_dark_1d"
[model.params]
clamp = 40
light = 5

[[solver]]
name = "random"
c = 20
discretisation = { kind = "distance", threshold = 0.25 }

[planning]
episodes = 20

[experiment]
runs = 3
seed = 7
)";

}  // namespace

TEST_F(ConfigTest, LoadsAValidFileAndFillsDefaults) {
  const std::string path = write("ok.toml", kValid);
  const ExperimentPlan plan = load_experiment(registry_, {path, std::nullopt, {}});
  ASSERT_EQ(plan.points.size(), 1u);
  const ExperimentConfig& c = plan.points[0];
  EXPECT_EQ(c.model.scenario, "light_dark_1d");
  EXPECT_EQ(c.model_name, "light_dark_1d");
  EXPECT_EQ(c.model.params.integer("clamp"), 40);
  EXPECT_EQ(c.model.params.real("light"), 5.0);         // an integer where a real is expected
  EXPECT_EQ(c.model.params.integer("max_steps"), 100);  // scenario default
  ASSERT_EQ(c.solvers.size(), 1u);
  const SolverEntry& s = c.solvers[0];
  EXPECT_EQ(s.label, "random");
  EXPECT_EQ(s.name, "random");
  EXPECT_TRUE(std::holds_alternative<double>(s.params.values().at("c")));
  EXPECT_EQ(s.params.real("c"), 20.0);
  EXPECT_EQ(s.params.string("discretisation.kind"), "distance");  // inline table flattened
  EXPECT_EQ(s.params.real("discretisation.threshold"), 0.25);
  EXPECT_EQ(s.params.real("discretisation.width"), 1.0);  // default
  EXPECT_EQ(s.params.integer("k"), 3);
  // `given` keeps only what the file set.
  EXPECT_EQ(s.given.values().size(), 3u);
  EXPECT_EQ(c.planning.episodes, 20);
  EXPECT_EQ(c.planning.time_s, 1.0);
  EXPECT_EQ(c.planning.particles, 1000);
  EXPECT_EQ(c.experiment.runs, 3);
  EXPECT_EQ(c.experiment.seed, 7u);
  EXPECT_EQ(c.experiment.threads, 0);
  EXPECT_EQ(c.experiment.max_steps, 0);
  EXPECT_TRUE(c.point.empty());
}

TEST_F(ConfigTest, UnknownKeyCitesFileLineColumnSuggestionAndValidKeys) {
  const std::string path = write("typo.toml", R"([model]
scenario = "light_dark_1d"

[[solver]]
name = "random"
  cc = 3.0
)");
  const ConfigCheck c = check(path);
  ASSERT_EQ(c.diagnostics.size(), 1u);
  EXPECT_EQ(c.diagnostics[0].text(),
            path +
                ":6:3: error: unknown key 'cc' in [[solver]] 'random'; did you mean 'c'? "
                "(valid keys: name, label, c, k, fail_at_step, flag, discretisation.kind, "
                "discretisation.width, discretisation.threshold, weights)");
  // The rendering with excerpts shows the line and a caret under the column.
  EXPECT_NE(c.render(true).find("\n      cc = 3.0\n      ^\n"), std::string::npos)
      << c.render(true);
}

TEST_F(ConfigTest, CollectsEveryErrorBeforeFailing) {
  const std::string path = write("many.toml", R"([model]
scenario = "light_dark_1d"
[model.params]
clmap = 3
discount = 1.5

[[solver]]
name = "random"
k = 2.5
discretisation = { kind = "hex", widht = 1.0 }

[planning]
time_s = "fast"
runs = 3

[experiment]
runs = 0
seed = -1
threds = 2
)");
  const ConfigCheck c = check(path);
  const auto t = texts(c);
  ASSERT_EQ(t.size(), 10u) << c.render(false);
  std::vector<std::string> ld_params;
  for (const auto& spec : registry_.find_scenario("light_dark_1d")->params)
    ld_params.push_back(spec.name);
  EXPECT_EQ(t[0], path +
                      ":4:1: error: unknown key 'clmap' in [model.params] of scenario "
                      "'light_dark_1d'; did you mean 'clamp'? (valid keys: " +
                      join_names(ld_params) + ")");
  EXPECT_EQ(t[1], path +
                      ":5:12: error: 'discount' = 1.5 is outside [0, 1] in [model.params] of "
                      "scenario 'light_dark_1d'");
  EXPECT_EQ(t[2], path +
                      ":9:5: error: 'k' in [[solver]] 'random' must be an integer, got a "
                      "floating-point number");
  EXPECT_EQ(t[3], path +
                      ":10:27: error: 'discretisation.kind' = \"hex\" is not one of \"grid\" "
                      "\"distance\" in [[solver]] 'random'");
  EXPECT_EQ(t[4], path +
                      ":10:34: error: unknown key 'widht' in 'discretisation' of [[solver]] "
                      "'random'; did you mean 'width'? (valid keys: kind, width, threshold)");
  EXPECT_EQ(t[5], path +
                      ":13:10: error: 'time_s' in [planning] must be a number, got a string "
                      "(\"fast\"; write numbers and booleans without quotes)");
  EXPECT_EQ(t[6], path +
                      ":14:1: error: unknown key 'runs' in [planning]; 'runs' belongs in "
                      "[experiment] (valid keys: time_s, episodes, particles, rejuvenation_moves)");
  EXPECT_EQ(t[7], path + ":17:8: error: 'runs' = 0 is outside [1, 1000000000] in [experiment]");
  EXPECT_EQ(t[8], path + ":18:8: error: 'seed' = -1 is outside [0, 18446744073709551615] in [experiment]");
  EXPECT_EQ(t[9], path +
                      ":19:1: error: unknown key 'threds' in [experiment]; did you mean "
                      "'threads'? (valid keys: runs, seed, threads, max_steps, output)");
  EXPECT_FALSE(c.truncated);
}

TEST_F(ConfigTest, LoadThrowsConfigErrorWithAllMessagesAndTheFirstPosition) {
  const std::string path = write("bad.toml", R"([model]
scenario = "light_drak_1d"
[[solver]]
name = "magicsolver"
)");
  std::vector<std::string> solver_names, scenario_names;
  for (const auto& s : registry_.solvers()) solver_names.push_back(s.name);
  for (const auto& s : registry_.scenarios()) scenario_names.push_back(s.name);
  try {
    load_experiment(registry_, {path, std::nullopt, {}});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::config);
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 12);
    const std::string msg = e.what();
    EXPECT_EQ(msg, path +
                       ":2:12: error: unknown scenario 'light_drak_1d'; did you mean "
                       "'light_dark_1d'? (valid scenarios: " +
                       join_names(scenario_names) + ")\n" + path +
                       ":4:8: error: unknown solver 'magicsolver' (valid solvers: " +
                       join_names(solver_names) + ")");
  }
}

TEST_F(ConfigTest, SyntaxErrorCitesPosition) {
  const std::string path = write("syntax.toml", "[model]\nscenario = \"light_dark_1d\n");
  const ConfigCheck c = check(path);
  ASSERT_EQ(c.diagnostics.size(), 1u);
  EXPECT_EQ(c.diagnostics[0].file, path);
  EXPECT_EQ(c.diagnostics[0].line, 2);
  EXPECT_GT(c.diagnostics[0].column, 1);
  EXPECT_EQ(c.diagnostics[0].text().rfind(path + ":2:", 0), 0u) << c.diagnostics[0].text();
}

TEST_F(ConfigTest, MissingSectionsAndBudget) {
  const std::string path = write("empty.toml", "[planning]\ntime_s = 0\nepisodes = 0\n");
  const auto t = texts(check(path));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0], path +
                      ":1:1: error: missing [model] table: give scenario = \"...\" or "
                      "script = \"...\"");
  EXPECT_EQ(t[1], path + ":1:1: error: missing [[solver]]: name at least one solver to run");
  EXPECT_NE(t[2].find("[planning] sets no budget"), std::string::npos);
}

TEST_F(ConfigTest, MissingFileIsNotFound) {
  try {
    check((dir_ / "nope.toml").string());
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::not_found);
  }
}

TEST_F(ConfigTest, OverridesApplyByDottedPathBeforeValidation) {
  const std::string path = write("ok.toml", kValid);
  ExperimentPlan plan = load_experiment(
      registry_, {path,
                  std::nullopt,
                  {parse_override("solver.random.c=30"), parse_override("model.params.clamp = 50"),
                   parse_override("solver.random.discretisation.width=2"),
                   parse_override("experiment.runs=5", "--runs"),
                   string_override("experiment.output", "out dir/r.jsonl", "--out")}});
  const ExperimentConfig& c = plan.points[0];
  EXPECT_EQ(c.solvers[0].params.real("c"), 30.0);
  EXPECT_EQ(c.solvers[0].params.real("discretisation.width"), 2.0);
  EXPECT_EQ(c.solvers[0].params.string("discretisation.kind"), "distance");  // kept
  EXPECT_EQ(c.model.params.integer("clamp"), 50);
  EXPECT_EQ(c.experiment.runs, 5);
  EXPECT_EQ(c.experiment.output, "out dir/r.jsonl");

  // A bare word is taken as a string.
  plan = load_experiment(
      registry_, {path, std::nullopt, {parse_override("solver.random.discretisation.kind=grid")}});
  EXPECT_EQ(plan.points[0].solvers[0].params.string("discretisation.kind"), "grid");
}

TEST_F(ConfigTest, OverrideErrorsCiteTheOverride) {
  const std::string path = write("ok.toml", kValid);
  const auto t =
      texts(check(path, {parse_override("solver.random.c=-1"), parse_override("solver.pomcp.c=1"),
                         parse_override("experiment.runs=many", "--runs"),
                         parse_override("planning.budget=3")}));
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0],
            "--set solver.pomcp.c=1: error: 'solver.pomcp.c': no [[solver]] is called "
            "'pomcp' (solvers: random)");
  EXPECT_EQ(t[1],
            "--set solver.random.c=-1: error: 'c' = -1.0 is outside [0, inf] in "
            "[[solver]] 'random'");
  EXPECT_EQ(t[2],
            "--set planning.budget=3: error: unknown key 'budget' in [planning] (valid "
            "keys: time_s, episodes, particles, rejuvenation_moves)");
  EXPECT_EQ(t[3],
            "--runs many: error: 'runs' in [experiment] must be an integer, got a string "
            "(\"many\"; write numbers and booleans without quotes)");
  EXPECT_THROW(parse_override("no_equals_sign"), Error);
}

TEST_F(ConfigTest, LabelsDistinguishEntriesOfOneSolver) {
  const std::string dup = write("dup.toml", R"([model]
scenario = "light_dark_1d"
[[solver]]
name = "random"
[[solver]]
name = "random"
)");
  const auto t = texts(check(dup));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], dup +
                      ":6:8: error: two [[solver]] entries are called 'random' (the first at "
                      "line 3); give each a distinct label = \"...\"");

  const std::string ok = write("labels.toml", R"([model]
scenario = "light_dark_1d"
[[solver]]
name = "random"
label = "narrow"
discretisation.width = 0.5
[[solver]]
name = "random"
label = "wide"
)");
  const ExperimentPlan plan = load_experiment(
      registry_, {ok, std::nullopt, {parse_override("solver.wide.discretisation.width=4.0")}});
  const auto& s = plan.points[0].solvers;
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].label, "narrow");
  EXPECT_EQ(s[0].params.real("discretisation.width"), 0.5);  // dotted key form
  EXPECT_EQ(s[1].label, "wide");
  EXPECT_EQ(s[1].params.real("discretisation.width"), 4.0);
}

TEST_F(ConfigTest, SweepsExpandEveryCombinationAndValidateEachPoint) {
  const std::string path = write("sweep.toml", std::string(kValid) + R"(
[[sweep]]
key = "solver.random.discretisation.threshold"
values = [0.5, 1, 2.0]

[[sweep]]
key = "model.params.light"
values = [3, 4]
)");
  const ExperimentPlan plan = load_experiment(registry_, {path, std::nullopt, {}});
  ASSERT_EQ(plan.points.size(), 6u);
  ASSERT_EQ(plan.sweep.size(), 2u);
  EXPECT_EQ(plan.points[0].point_label(),
            "solver.random.discretisation.threshold=0.5, model.params.light=3");
  EXPECT_EQ(plan.points[1].point_label(),
            "solver.random.discretisation.threshold=0.5, model.params.light=4");
  EXPECT_EQ(plan.points[2].point_label(),
            "solver.random.discretisation.threshold=1, model.params.light=3");
  EXPECT_EQ(plan.points[5].solvers[0].params.real("discretisation.threshold"), 2.0);
  EXPECT_EQ(plan.points[5].model.params.real("light"), 4.0);
  EXPECT_EQ(plan.points[2].solvers[0].params.real("discretisation.threshold"), 1.0);
  EXPECT_EQ(plan.points[0].point[1].json, "3");
  // The base (no sweep applied) keeps the file's values.
  EXPECT_EQ(plan.base.solvers[0].params.real("discretisation.threshold"), 0.25);
  EXPECT_NE(
      plan.effective_toml().find("[[sweep]]\nkey = \"model.params.light\"\nvalues = [3, 4]\n"),
      std::string::npos)
      << plan.effective_toml();

  // A bad value is reported at its own position in the values array.
  const std::string bad = write("badsweep.toml", std::string(kValid) + R"(
[[sweep]]
key = "solver.random.k"
values = [2, 500, 3]
)");
  const auto t = texts(check(bad));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], bad + ":22:14: error: 'k' = 500 is outside [1, 100] in [[solver]] 'random'");
}

TEST_F(ConfigTest, ScriptPathsResolveRelativeToTheTomlFile) {
  std::vector<ModelSpec> seen;
  registry_.set_script_loader(
      ScriptLoader{{int_param("memory_mb", 64, "memory limit", 1)},
                   [&seen](const ModelSpec& spec) -> std::shared_ptr<const ModelFactory> {
                     seen.push_back(spec);
                     throw Error(ErrorCode::script, "not a real loader", spec.script_path, 3, 7);
                   }});
  write("models/m.lua", "return {}\n");
  const std::string path = write("exp/sub/e.toml", R"([model]
script = "../../models/m.lua"
memory_mb = 16
[model.params]
noise = 0.5
gains = [1, 2]
[[solver]]
name = "random"
)");
  const ExperimentPlan plan = load_experiment(registry_, {path, std::nullopt, {}});
  const ModelSpec& m = plan.points[0].model;
  EXPECT_EQ(fs::path(m.script_path), (dir_ / "models" / "m.lua").lexically_normal());
  EXPECT_TRUE(fs::path(m.script_path).is_absolute());
  EXPECT_EQ(plan.points[0].model_name, "../../models/m.lua");
  EXPECT_EQ(m.script_options.integer("memory_mb"), 16);
  EXPECT_EQ(m.params.real("noise"), 0.5);
  EXPECT_EQ(m.params.real_list("gains"), (std::vector<double>{1.0, 2.0}));

  // The deep check loads the script: its error keeps the script's position.
  const ConfigCheck deep = check_experiment(registry_, {path, std::nullopt, {}}, true);
  ASSERT_EQ(deep.diagnostics.size(), 1u);
  EXPECT_EQ(deep.diagnostics[0].text(), m.script_path + ":3:7: error: not a real loader");
  ASSERT_EQ(seen.size(), 1u);

  const std::string missing = write("exp/missing.toml", R"([model]
script = "nothere.lua"
[[solver]]
name = "random"
)");
  const auto t = texts(check(missing));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], missing + ":2:10: error: script 'nothere.lua' not found (looked for " +
                      (dir_ / "exp" / "nothere.lua").string() + ")");
}

TEST_F(ConfigTest, ScriptsNeedALoader) {
  write("m.lua", "return {}\n");
  const std::string path =
      write("e.toml", "[model]\nscript = \"m.lua\"\n[[solver]]\nname = \"random\"\n");
  const auto t = texts(check(path));
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], path +
                      ":2:10: error: this build of labecop has no script models (built "
                      "without Lua)");
}

TEST_F(ConfigTest, EffectiveConfigurationRoundTrips) {
  const std::string path = write("ok.toml", kValid);
  const ExperimentPlan plan = load_experiment(registry_, {path, std::nullopt, {}});
  const std::string effective = plan.effective_toml();
  EXPECT_NE(effective.find("discretisation.kind = \"distance\"\n"), std::string::npos) << effective;
  EXPECT_NE(effective.find("max_steps = 100\n"), std::string::npos);  // scenario default filled
  const std::string again = write("again.toml", effective);
  const ExperimentPlan plan2 = load_experiment(registry_, {again, std::nullopt, {}});
  // Equal up to the "# from <file>" comment line.
  auto strip = [](std::string s) {
    const auto a = s.find("# from ");
    return s.erase(a, s.find('\n', a) - a);
  };
  EXPECT_EQ(strip(plan2.effective_toml()), strip(effective));
}

TEST_F(ConfigTest, RootAndSolverShapeErrors) {
  const std::string path = write("shape.toml", R"(schema = 2
experimnet = 1
[model]
scenario = "light_dark_1d"
[solver]
name = "random"
)");
  const auto t = texts(check(path));
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0], path + ":1:10: error: unsupported schema 2 (this labecop reads schema 1)");
  EXPECT_EQ(t[1], path +
                      ":2:1: error: unknown key 'experimnet' in the top level; did you mean "
                      "'experiment'? (valid keys: schema, model, solver, planning, experiment, "
                      "sweep)");
  EXPECT_EQ(t[2].rfind(path + ":5:1: error: 'solver' must be an array of tables", 0), 0u) << t[2];
}

TEST_F(ConfigTest, ParamsFromTomlText) {
  const ParamTable& table = test_support::random_solver_info().params;
  const Params p = parse_params_toml("c = 2\ndiscretisation = { kind = \"distance\" }\n", table,
                                     "solver random");
  EXPECT_EQ(p.real("c"), 2.0);
  EXPECT_EQ(p.string("discretisation.kind"), "distance");
  EXPECT_TRUE(parse_params_toml("", table, "x").values().empty());
  try {
    parse_params_toml("c = \"big\"\nzz = 1\n", table, "solver random");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::config);
    EXPECT_EQ(std::string(e.what()),
              "<solver random>:1:5: error: 'c' in solver random must be a number, got a string "
              "(\"big\"; write numbers and booleans without quotes)\n"
              "<solver random>:2:1: error: unknown key 'zz' in solver random (valid keys: c, k, "
              "fail_at_step, flag, discretisation.kind, discretisation.width, "
              "discretisation.threshold, weights)");
  }
}

TEST(EditDistance, SuggestsOnlyCloseNames) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(closest_name("ucb_constnat", {"ucb_constant", "c"}), "ucb_constant");
  EXPECT_EQ(closest_name("zzz", {"runs", "seed"}), std::nullopt);
  EXPECT_EQ(closest_name("Seed", {"runs", "seed"}), "seed");
}

TEST_F(ConfigTest, ErrorListIsCapped) {
  std::string text = "[model]\nscenario = \"light_dark_1d\"\n[[solver]]\nname = \"random\"\n";
  for (int i = 0; i < 25; ++i) text += "bogus_" + std::to_string(100 + i) + " = 1\n";
  const std::string path = write("capped.toml", text);
  const ConfigCheck c = check(path);
  EXPECT_EQ(c.diagnostics.size(), kMaxConfigErrors);
  EXPECT_TRUE(c.truncated);
  EXPECT_NE(c.render(false).find("(more errors not shown; fix these first)"), std::string::npos);
}

// The typed setters of the C ABI (--time, --runs, --seed, ...) give a value,
// not text: it reaches the configuration as it was given, and its problems
// are cited and worded as those of the same value written as text.
TEST_F(ConfigTest, TypedOverridesCarryTheirValueAndCiteLikeText) {
  const std::string path = write("ok.toml", kValid);
  const ExperimentPlan plan = load_experiment(
      registry_, {path,
                  std::nullopt,
                  {Override{"planning.time_s", ConfigValue(0.1 + 0.2), "--time"},
                   Override{"experiment.runs", ConfigValue(std::int64_t{7}), "--runs"},
                   Override{"experiment.seed", ConfigValue(std::uint64_t{42}), "--seed"}}});
  EXPECT_EQ(plan.points[0].planning.time_s, 0.1 + 0.2);
  EXPECT_EQ(plan.points[0].experiment.runs, 7);
  EXPECT_EQ(plan.points[0].experiment.seed, 42u);

  const auto typed = texts(check(
      path,
      {Override{"planning.time_s", ConfigValue(-1.0), "--time"},
       Override{"experiment.runs", ConfigValue(std::int64_t{0}), "--runs"},
       Override{"experiment.max_steps", ConfigValue(std::int64_t{-1}), "--max-steps"}}));
  const auto as_text =
      texts(check(path, {parse_override("planning.time_s=-1.0", "--time"),
                         parse_override("experiment.runs=0", "--runs"),
                         parse_override("experiment.max_steps=-1", "--max-steps")}));
  ASSERT_EQ(typed.size(), 3u);
  EXPECT_EQ(typed, as_text);
  EXPECT_EQ(typed[0].rfind("--time -1.0: error: ", 0), 0u) << typed[0];
  EXPECT_EQ(typed[1].rfind("--runs 0: error: ", 0), 0u) << typed[1];
  EXPECT_EQ(typed[2],
            "--max-steps -1: error: 'max_steps' = -1 is outside [0, 2147483647] in [experiment]");

  EXPECT_EQ(ConfigValue(3.0).text(), "3.0");
  EXPECT_EQ(ConfigValue(std::string("a b")).text(), "\"a b\"");
  EXPECT_EQ(ConfigValue::parse("grid").text(), "grid");
}
