// engine/common/yaml_reader: every error reads "<file>:<line>: <key>: <problem>".

#include "engine/common/yaml_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace automoma
