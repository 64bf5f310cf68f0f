// Hostile experiment files and overrides: nesting beyond the limit, files
// that are not regular or too large, seeds over the whole uint64 range
// (docs/toml-reference.md §Limits).
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <limits>

#include "labecop/config.hpp"
#include "labecop/error.hpp"
#include "labecop/input_file.hpp"
#include "test_planners.hpp"

using namespace labecop;
namespace fs = std::filesystem;

namespace {

const char* kTooDeep =
    "error: this key or value is nested deeper than 64 levels (each table, dotted-key part, "
    "array and inline table is one level)";

const std::string kMinimal = R"(
[model]
scenario = "light_dark_1d"
[[solver]]
name = "random"
[planning]
episodes = 5
)";

std::string repeated(const std::string& piece, std::size_t n, const std::string& sep = "") {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += (i ? sep : "") + piece;
  return out;
}

class ConfigLimitsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("labecop_limits_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  std::vector<std::string> texts(const std::string& path, std::vector<Override> overrides = {}) {
    const ConfigCheck c =
        check_experiment(registry_, ConfigInput{path, std::nullopt, std::move(overrides)}, false);
    std::vector<std::string> out;
    for (const auto& d : c.diagnostics) out.push_back(d.text());
    return out;
  }

  fs::path dir_;
  Registry registry_ = test_support::test_registry();
};

}  // namespace

// 50,000 levels made toml++ overflow the stack (rc 139); the text is refused
// at the 65th part, before parsing.
TEST_F(ConfigLimitsTest, DeepDottedKeyIsAnErrorAtItsPosition) {
  const std::string path = write("deep.toml", repeated("a", 50000, ".") + " = 1\n");
  const auto t = texts(path);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], path + ":1:129: " + kTooDeep);
}

TEST_F(ConfigLimitsTest, DeepHeadersArraysAndInlineTablesAreErrors) {
  const std::string header = write("header.toml", "x = 1\n[" + repeated("a", 50000, ".") + "]\n");
  EXPECT_EQ(texts(header), std::vector<std::string>{header + ":2:130: " + kTooDeep});
  const std::string arrays = write("arrays.toml", "x = " + repeated("[", 100) + repeated("]", 100));
  EXPECT_EQ(texts(arrays), std::vector<std::string>{arrays + ":1:68: " + kTooDeep});
  // Dotted keys inside inline tables add up; toml++ counts only the braces.
  const std::string inl =
      write("inline.toml", "x = " + repeated("{" + repeated("a", 20, ".") + " = ", 4) + "1" +
                               repeated("}", 4) + "\n");
  ASSERT_EQ(texts(inl).size(), 1u);
  EXPECT_NE(texts(inl)[0].find(kTooDeep), std::string::npos);
}

// 64 levels are fine; strings and comments with dots and brackets do not count.
TEST_F(ConfigLimitsTest, NestingAtTheLimitAndQuotedTextPass) {
  const std::string path =
      write("ok.toml", "[[solver]]\nname = \"random\"\n# [[[[ a.b.c.d\nlabel = \"a.b.c[[[{{{\"\n" +
                           kMinimal.substr(kMinimal.find("[planning]")) +
                           "[model]\nscenario = 'light_dark_1d' # {{{{\n");
  EXPECT_EQ(texts(path), std::vector<std::string>{});
  const std::string at_limit = write("limit.toml", repeated("a", 64, ".") + " = 1\n");
  const auto t = texts(at_limit);
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t[0].find("nested deeper"), std::string::npos) << t[0];
}

TEST_F(ConfigLimitsTest, DeepOverridesAreRefusedToo) {
  const std::string path = write("ok.toml", kMinimal);
  const std::string key = repeated("a", 50000, ".");
  const auto t = texts(path, {parse_override(key + "=1")});
  ASSERT_FALSE(t.empty());
  EXPECT_EQ(t[0],
            "--set " + key.substr(0, 120) + "... (100001 characters): error: '" +
                key.substr(0, 120) +
                "... (99999 characters)': the key path with its value is nested deeper than 64 "
                "levels (each table, dotted-key part, array and inline table is one level)");
  try {
    parse_override("model.params.x={" + repeated("a", 100, ".") + " = 1}");
    FAIL() << "a deep value was taken";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::invalid);
    EXPECT_NE(std::string(e.what()).find("the value is nested deeper than 64 levels"),
              std::string::npos)
        << e.what();
  }
}

TEST_F(ConfigLimitsTest, ExperimentFileMustBeARegularFileUnderTheCap) {
  auto read_error = [&](const std::string& path) -> std::string {
    try {
      check_experiment(registry_, ConfigInput{path, std::nullopt, {}}, false);
    } catch (const Error& e) {
      return std::to_string(static_cast<int>(e.code())) + " " + e.what();
    }
    return "no error";
  };
  EXPECT_EQ(read_error(dir_.string()), "-8 cannot read the experiment file '" + dir_.string() +
                                           "': it is a directory, not a file");
  EXPECT_EQ(read_error("/dev/zero"),
            "-8 cannot read the experiment file '/dev/zero': it is a character device, not a "
            "regular file");
  const std::string fifo = (dir_ / "fifo.toml").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(read_error(fifo), "-8 cannot read the experiment file '" + fifo +
                                  "': it is a FIFO (named pipe), not a regular file");
  const std::string big = write("big.toml", std::string(kExperimentFile.max_bytes + 1, '#'));
  EXPECT_EQ(read_error(big), "-8 cannot read the experiment file '" + big +
                                 "': it has 1048577 bytes, more than the 1 MiB limit for "
                                 "experiment files");
  EXPECT_EQ(
      read_error((dir_ / "none.toml").string()),
      "-3 cannot open the experiment file '" + (dir_ / "none.toml").string() + "': no such file");
  const std::string at_cap = write("cap.toml", std::string(kExperimentFile.max_bytes, '#'));
  EXPECT_EQ(read_input_file(at_cap, kExperimentFile).size(), kExperimentFile.max_bytes);
}

// TOML integers stop at 2^63 - 1; larger seeds come as digit strings from the
// file, from --seed / lbc_experiment_set_seed and from --set, and go back out
// as strings in the effective configuration.
TEST_F(ConfigLimitsTest, SeedsCoverTheWholeUint64Range) {
  constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
  constexpr std::uint64_t kHalf = std::uint64_t{1} << 63;
  const std::string path =
      write("seed.toml", kMinimal + "[experiment]\nseed = \"18446744073709551615\"\n");
  const ExperimentPlan plan = load_experiment(registry_, {path, std::nullopt, {}});
  EXPECT_EQ(plan.points[0].experiment.seed, kMax);
  const std::string effective = plan.effective_toml();
  EXPECT_NE(effective.find("seed = \"18446744073709551615\"\n"), std::string::npos);
  const std::string again = write("again.toml", effective);
  EXPECT_EQ(load_experiment(registry_, {again, std::nullopt, {}}).points[0].experiment.seed, kMax);

  const std::string plain = write("plain.toml", kMinimal);
  for (const Override& o : {Override{"experiment.seed", ConfigValue(kHalf), "--seed"},
                            parse_override("experiment.seed=9223372036854775808")}) {
    const ExperimentPlan p = load_experiment(registry_, {plain, std::nullopt, {o}});
    EXPECT_EQ(p.points[0].experiment.seed, kHalf) << o.value.text();
  }
  EXPECT_EQ(
      load_experiment(registry_, {plain, std::nullopt, {parse_override("experiment.seed=12")}})
          .points[0]
          .experiment.seed,
      12u);
}

TEST_F(ConfigLimitsTest, BadSeedsSayWhatIsValid) {
  const std::string path = write("seed.toml", kMinimal + "[experiment]\nseed = \"1e3\"\n");
  EXPECT_EQ(texts(path), std::vector<std::string>{
                             path + ":9:8: error: 'seed' in [experiment] must be an integer, or a "
                                    "string of decimal digits for seeds above "
                                    "9223372036854775807, got a string (\"1e3\")"});
  const std::string over =
      write("over.toml", kMinimal + "[experiment]\nseed = \"18446744073709551616\"\n");
  EXPECT_EQ(texts(over), std::vector<std::string>{
                             over + ":9:8: error: 'seed' = \"18446744073709551616\" is outside "
                                    "[0, 18446744073709551615] in [experiment]"});
}

TEST_F(ConfigLimitsTest, ParticlesAreCappedAtTheSharedLimit) {
  const std::string path = write("p.toml", kMinimal);
  const auto t = texts(path, {parse_override("planning.particles=100000000")});
  EXPECT_EQ(t, std::vector<std::string>{"--set planning.particles=100000000: error: 'particles' = "
                                        "100000000 is outside [1, 10000000] in [planning]"});
}
