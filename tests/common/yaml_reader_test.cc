// engine/common/yaml_reader: every error reads "<file>:<line>: <key>: <problem>".

#include "engine/common/yaml_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>

#include "tests/common/assets.h"
#include "tests/common/parser_bombs.h"
#include "tests/common/small_stack.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

using ::automoma::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr absl::StatusCode kInvalid = absl::StatusCode::kInvalidArgument;

YAML::Node Parse(const std::string& text) {
  absl::StatusOr<YAML::Node> node = ParseYamlText(text, "t.yaml");
  EXPECT_TRUE(node.ok()) << node.status();
  return node.ok() ? *node : YAML::Node();
}

TEST(YamlReaderTest, ParseErrorsNameFileAndLine) {
  EXPECT_THAT(ParseYamlText("a: 1\nb: [unclosed\n", "t.yaml"),
              StatusIs(kInvalid, HasSubstr("t.yaml:3: malformed YAML")));
  EXPECT_THAT(ParseYamlFile("/nonexistent/x.yaml", "robot config"),
              StatusIs(absl::StatusCode::kNotFound,
                       HasSubstr("cannot read robot config '/nonexistent/x.yaml'")));
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("automoma_yaml_reader_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  std::ofstream(path) << "a:\n  b: [1, 2\n";
  EXPECT_THAT(ParseYamlFile(path, "scene file"), StatusIs(kInvalid, HasSubstr(path + ":")));
  std::filesystem::remove(path);
}

TEST(YamlReaderTest, ScalarsAndTheirErrors) {
  const YAML::Node root = Parse(
      "s: text\nempty: ''\nd: 1.5\nnan: .nan\nword: heavy\ni: 7\nf: 1.5\nu: 18446744073709551615\n"
      "t: true\ny: yes\nlist: [1, 2]\n");
  const YamlReader yaml("t.yaml");
  EXPECT_EQ(*yaml.String(root["s"], "s"), "text");
  EXPECT_EQ(*yaml.String(root["empty"], "empty"), "");
  EXPECT_THAT(yaml.NonEmptyString(root["empty"], "empty"),
              StatusIs(kInvalid, HasSubstr("t.yaml:2: empty: expected a non-empty string")));
  EXPECT_THAT(yaml.String(root["list"], "list"),
              StatusIs(kInvalid, HasSubstr("t.yaml:11: list: expected a string")));
  EXPECT_DOUBLE_EQ(*yaml.Double(root["d"], "d"), 1.5);
  EXPECT_THAT(yaml.Double(root["nan"], "nan"),
              StatusIs(kInvalid, HasSubstr("t.yaml:4: nan: expected a finite number, got '.nan'")));
  EXPECT_THAT(
      yaml.Double(root["word"], "a.b"),
      StatusIs(kInvalid, HasSubstr("t.yaml:5: a.b: expected a finite number, got 'heavy'")));
  EXPECT_THAT(yaml.Positive(root["i"], "i"), ::testing::Not(StatusIs(kInvalid, ::testing::_)));
  EXPECT_EQ(*yaml.Int(root["i"], "i"), 7);
  EXPECT_THAT(yaml.Int(root["f"], "f"),
              StatusIs(kInvalid, HasSubstr("t.yaml:7: f: expected an integer, got '1.5'")));
  EXPECT_EQ(*yaml.Uint64(root["u"], "u"), 18446744073709551615ull);
  EXPECT_TRUE(*yaml.Bool(root["t"], "t"));
  EXPECT_THAT(yaml.Bool(root["y"], "y"),
              StatusIs(kInvalid, HasSubstr("t.yaml:10: y: expected true or false")));
  EXPECT_TRUE(*yaml.Bool(root["y"], "y", /*yaml11_spellings=*/true));
  // An absent key has no line: the file alone.
  EXPECT_THAT(yaml.Double(root["absent"], "absent"),
              StatusIs(kInvalid, HasSubstr("t.yaml: absent: expected a number")));
}

TEST(YamlReaderTest, StructureListsAndPoses) {
  const YAML::Node root = Parse(
      "mount:\n  xyz: [1, 2, 3]\n  rpy: [0, 0, 1.5707963267948966]\n  bad: 1\n"
      "range: [2, 1]\nmap: {a: 1, b: 2}\nshort: [1, 2]\n");
  const YamlReader yaml("t.yaml");
  EXPECT_THAT(
      yaml.CheckKeys(root, "", {"mount", "range", "map"}),
      StatusIs(kInvalid, HasSubstr("t.yaml:7: unknown key 'short' (known: map, mount, range)")));
  EXPECT_THAT(yaml.CheckKeys(root["mount"], "mount", {"xyz", "rpy"}),
              StatusIs(kInvalid, HasSubstr("t.yaml:4: mount: unknown key 'bad'")));
  EXPECT_THAT(yaml.CheckMap(root["short"], "short"),
              StatusIs(kInvalid, HasSubstr("t.yaml:7: short: expected a map")));
  EXPECT_THAT(yaml.CheckSequence(root["map"], "map"),
              StatusIs(kInvalid, HasSubstr("t.yaml:6: map: expected a list")));
  EXPECT_THAT(yaml.Required(root["mount"], "mount", "parent_link"),
              StatusIs(kInvalid, HasSubstr("t.yaml:2: mount: missing required key 'parent_link'")));
  EXPECT_THAT(yaml.Required(root, "", "name"),
              StatusIs(kInvalid, HasSubstr("t.yaml:1: missing required key 'name'")));
  EXPECT_THAT(yaml.Vector3(root["short"], "short"),
              StatusIs(kInvalid, HasSubstr("t.yaml:7: short: expected 3 numbers, found 2")));
  EXPECT_THAT(yaml.Range(root["range"], "range"),
              StatusIs(kInvalid, HasSubstr("t.yaml:5: range: lower 2 > upper 1")));
  ASSERT_OK_AND_ASSIGN(const auto map, yaml.DoubleMap(root["map"], "map"));
  EXPECT_THAT(map, ElementsAre(std::pair<const std::string, double>{"a", 1.0},
                               std::pair<const std::string, double>{"b", 2.0}));
  ASSERT_OK_AND_ASSIGN(const Eigen::Isometry3d X, yaml.XyzRpyPose(root["mount"], "mount"));
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE((X.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_THAT(
      yaml.XyzRpyPose(Parse("p: {xyz: [1, .inf, 0]}\n")["p"], "p"),
      StatusIs(kInvalid, HasSubstr("t.yaml:1: p.xyz: expected a finite number, got '.inf'")));
  EXPECT_THAT(yaml.Annotate(root["map"], "map.a", absl::NotFoundError("inner")),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("t.yaml:6: map.a: inner")));
}

// ---- Limits (issue #14, defect 6) -----------------------------------------------

using ::automoma::testing::DeepYaml;
using ::automoma::testing::YamlAliasBomb;
using ::automoma::testing::YamlNesting;

TEST(YamlLimitsTest, AliasBombIsRefusedAtOnceNamingTheLimit) {
  // yaml-cpp shares aliased nodes, so the tree loads; any reader visiting it
  // sees 9^9 nodes. The bound only catches a hang.
  const std::string bomb = YamlAliasBomb(9, 9);
  EXPECT_LT(bomb.size(), 500u);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(
      ParseYamlText(bomb, "bomb.yaml"),
      StatusIs(kInvalid, HasSubstr("bomb.yaml:7: YAML node count with aliases expanded "
                                   "exceeds the limit of 1000000 (kMaxYamlExpandedNodes)")));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  // 3 levels of 100: 1,010,101 nodes, just over; 3 of 50: 127,551, fine.
  EXPECT_THAT(ParseYamlText(YamlAliasBomb(3, 100), "t.yaml"),
              StatusIs(kInvalid, HasSubstr("kMaxYamlExpandedNodes")));
  EXPECT_TRUE(ParseYamlText(YamlAliasBomb(3, 50), "t.yaml").ok());
}

TEST(YamlLimitsTest, DeepNestingIsRefusedBeforeYamlCppRecurses) {
  // yaml-cpp's own guard stops at 500 levels, ~0.5 KB of stack each: deeper
  // than a 128 KiB thread holds.
  struct Case {
    YamlNesting shape;
    int depth;
    int line;
  };
  for (const Case& c :
       {Case{YamlNesting::kFlowList, 100'000, 1}, Case{YamlNesting::kFlowMap, 100'000, 1},
        Case{YamlNesting::kBlockList, 100'000, 1},
        Case{YamlNesting::kBlockMap, 3'000, kMaxYamlDepth + 1}}) {
    const std::string text = DeepYaml(c.shape, c.depth);
    SCOPED_TRACE(text.substr(0, 40));
    ::automoma::testing::RunOnSmallStack(
        [&] {
          EXPECT_THAT(ParseYamlText(text, "deep.yaml"),
                      StatusIs(kInvalid, HasSubstr(absl::StrCat(
                                             "deep.yaml:", c.line,
                                             ": YAML nesting depth exceeds the limit of 64 levels "
                                             "(kMaxYamlDepth)"))));
        },
        size_t{128} << 10);
  }
}

TEST(YamlLimitsTest, NestingUpToTheLimitIsAccepted) {
  for (YamlNesting shape : {YamlNesting::kFlowList, YamlNesting::kFlowMap, YamlNesting::kBlockList,
                            YamlNesting::kBlockMap}) {
    SCOPED_TRACE(static_cast<int>(shape));
    EXPECT_TRUE(ParseYamlText(DeepYaml(shape, kMaxYamlDepth), "t.yaml").ok());
    EXPECT_THAT(ParseYamlText(DeepYaml(shape, kMaxYamlDepth + 1), "t.yaml"),
                StatusIs(kInvalid, HasSubstr("kMaxYamlDepth")));
  }
  // Brackets in block scalars, quoted scalars, plain scalars and comments open nothing.
  std::string text;
  for (int i = 0; i < kMaxYamlDepth - 1; ++i) text += std::string(i, ' ') + "a:\n";
  const std::string indent(kMaxYamlDepth - 1, ' ');
  const std::string brackets(100, '[');
  text += indent + "b: |\n" + indent + "  " + brackets + "\n" + indent + "  - - - - x: y\n";
  text += indent + "c: '" + brackets + " it''s'\n";
  text += indent + "d: \"" + brackets + "\\\" \"\n";
  text += indent + "e: x " + brackets + "\n";
  text += indent + "f: 1  # " + brackets + "\n";
  text += indent + "g: >-\n" + indent + "   {{{{\n";
  absl::StatusOr<YAML::Node> node = ParseYamlText(text, "t.yaml");
  ASSERT_TRUE(node.ok()) << node.status();
}

TEST(YamlLimitsTest, AliasCountIsLimited) {
  const auto aliases = [](int n) {
    std::string text = "a: &a 1\nb: [";
    for (int i = 0; i < n; ++i) text += "*a, ";
    return text + "1]\n";
  };
  EXPECT_TRUE(ParseYamlText(aliases(kMaxYamlAliases), "t.yaml").ok());
  EXPECT_THAT(ParseYamlText(aliases(kMaxYamlAliases + 1), "t.yaml"),
              StatusIs(kInvalid, HasSubstr("t.yaml:2: YAML alias count exceeds the limit of 10000 "
                                           "(kMaxYamlAliases)")));
}

TEST(YamlLimitsTest, AnAliasInsideItsOwnAnchorIsRefused) {
  // yaml-cpp builds a node that holds itself: a reader walking it never ends.
  EXPECT_THAT(ParseYamlText("a: &self [1, *self]\n", "t.yaml"),
              StatusIs(kInvalid, HasSubstr("t.yaml:1: YAML alias *self refers to a node that "
                                           "contains it")));
  EXPECT_THAT(ParseYamlText("a: &m {b: {c: *m}}\n", "t.yaml"),
              StatusIs(kInvalid, HasSubstr("alias *m refers to a node that contains it")));
  // yaml-cpp binds an anchor before its contents: *x inside b's &x is b.
  EXPECT_THAT(ParseYamlText("a: &x [1]\nb: &x [*x]\n", "t.yaml"),
              StatusIs(kInvalid, HasSubstr("t.yaml:2: YAML alias *x refers to a node that")));
  // A redefined anchor is a new node; aliases before and after it are fine.
  ASSERT_OK_AND_ASSIGN(const YAML::Node root,
                       ParseYamlText("a: &x [1]\nb: *x\nc: &x [2]\nd: *x\n", "t.yaml"));
  EXPECT_EQ(root["b"][0].as<int>(), 1);
  EXPECT_EQ(root["d"][0].as<int>(), 2);
}

TEST(YamlLimitsTest, TooLargeTextIsRefusedNamingTheLimit) {
  std::string text = "a: 1\n#";
  text.append(kMaxYamlBytes, ' ');
  EXPECT_THAT(ParseYamlText(text, "big.yaml"),
              StatusIs(kInvalid, HasSubstr(absl::StrCat("big.yaml: YAML text of ", text.size(),
                                                        " bytes exceeds the limit of 8388608 "
                                                        "bytes (kMaxYamlBytes)"))));
  text.resize(kMaxYamlBytes);
  EXPECT_TRUE(ParseYamlText(text, "big.yaml").ok());
}

TEST(YamlLimitsTest, FilesGoThroughTheSameLimits) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("automoma_yaml_bomb_" + std::to_string(::getpid()) + ".yaml"))
                               .string();
  std::ofstream(path) << YamlAliasBomb();
  EXPECT_THAT(ParseYamlFile(path, "robot config"),
              StatusIs(kInvalid, HasSubstr(path + ":7: YAML node count with aliases expanded")));
  std::filesystem::remove(path);
}

TEST(YamlLimitsTest, RealConfigsAreWithinTheLimits) {
  std::vector<std::filesystem::path> roots = {::automoma::testing::ProjectFile("configs")};
  if (::automoma::testing::HaveSharedAssets())
    roots.push_back(::automoma::testing::SharedAssetsDir());
  int files = 0;
  for (const std::filesystem::path& root : roots) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".yaml" && ext != ".yml") continue;
      ++files;
      absl::StatusOr<YAML::Node> node = ParseYamlFile(entry.path(), "config");
      EXPECT_TRUE(node.ok()) << node.status();
    }
  }
  EXPECT_GE(files, 20);
}

}  // namespace
}  // namespace automoma
