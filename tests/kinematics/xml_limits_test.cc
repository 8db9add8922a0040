// XML parser limits (issue #14, defect 2): the URDF and SRDF loaders refuse
// too deep, too large or too attribute-heavy XML in the linear pre-scan
// (xml_scan_internal), before urdfdom's TinyXML, which recurses once per level
// (a 100,000-level inline URDF overflowed a request thread's stack) and takes
// time quadratic in the depth (30,000 levels: 10 s). Real URDFs still load.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <string>

#include "engine/kinematics/srdf.h"
#include "engine/kinematics/urdf_loader.h"
#include "engine/kinematics/xml_scan_internal.h"
#include "tests/common/assets.h"
#include "tests/common/small_stack.h"
#include "tests/common/status_matchers.h"

namespace automoma {
namespace {

namespace fs = std::filesystem;
using ::automoma::testing::RunOnSmallStack;
using ::automoma::testing::StatusIs;
using ::testing::HasSubstr;

constexpr absl::StatusCode kInvalid = absl::StatusCode::kInvalidArgument;

// A one-link URDF whose <link> holds `levels` nested <a> elements (urdfdom
// ignores unknown elements): 2 + levels levels in all, one per line.
std::string NestedUrdf(int levels) {
  std::string text = "<robot name=\"deep\">\n<link name=\"base\">\n";
  text.reserve(text.size() + 9 * static_cast<size_t>(levels) + 32);
  for (int i = 0; i < levels; ++i) text += "<a>\n";
  for (int i = 0; i < levels; ++i) text += "</a>\n";
  return text + "</link>\n</robot>\n";
}

// Nesting depth of a scanned document (the root is level 1).
int Depth(const internal::XmlDocument& doc) {
  int deepest = 0;
  for (size_t i = 0; i < doc.elements.size(); ++i) {
    int depth = 1;
    for (int at = doc.elements[i].parent; at >= 0; at = doc.elements[at].parent) ++depth;
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

TEST(XmlLimitsTest, HundredThousandLevelsAreRefusedOnASmallStack) {
  const std::string text = NestedUrdf(100'000);  // ~900 KB
  RunOnSmallStack([&] {
    EXPECT_THAT(LoadUrdfString(text, ""),
                StatusIs(kInvalid, HasSubstr("<string>: XML nesting depth exceeds 256 at line 257 "
                                             "(kMaxXmlDepth)")));
    EXPECT_THAT(ParseSrdfDisabledCollisions(text, "deep.srdf"),
                StatusIs(kInvalid, HasSubstr("deep.srdf: XML nesting depth exceeds 256")));
  });
}

TEST(XmlLimitsTest, ThirtyThousandLevelsReturnAtOnce) {
  // Before the limit TinyXML took ~10 s here; the bound only catches a hang.
  const std::string text = NestedUrdf(30'000);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THAT(LoadUrdfString(text, ""), StatusIs(kInvalid, HasSubstr("kMaxXmlDepth")));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(XmlLimitsTest, TheDeepestAcceptedUrdfLoadsOnASmallStack) {
  // 256 levels: urdfdom's recursion at the limit fits a 256 KiB stack.
  RunOnSmallStack([] {
    absl::StatusOr<KinematicTree> tree = LoadUrdfString(NestedUrdf(internal::kMaxXmlDepth - 2), "");
    ASSERT_TRUE(tree.ok()) << tree.status();
    EXPECT_EQ(tree->root_link, "base");
  });
  EXPECT_THAT(LoadUrdfString(NestedUrdf(internal::kMaxXmlDepth - 1), ""),
              StatusIs(kInvalid, HasSubstr("XML nesting depth exceeds 256 at line 257")));
}

TEST(XmlLimitsTest, SelfClosingElementsCountAsALevel) {
  std::string text;
  for (int i = 0; i < internal::kMaxXmlDepth - 1; ++i) text += "<a>";
  const std::string closing = [] {
    std::string c;
    for (int i = 0; i < internal::kMaxXmlDepth - 1; ++i) c += "</a>";
    return c;
  }();
  EXPECT_TRUE(internal::ScanXml(text + "<b/>" + closing).ok());
  EXPECT_THAT(internal::ScanXml(text + "<a><b/></a>" + closing),
              StatusIs(kInvalid, HasSubstr("XML nesting depth exceeds 256 at line 1")));
}

TEST(XmlLimitsTest, TooManyAttributesAreRefusedNamingTheElement) {
  // Duplicate-attribute checks (here and in TinyXML) are quadratic per element.
  std::string many = "<robot name=\"r\">\n<link name=\"l\">\n<a";
  for (int i = 0; i < 100'000; ++i) many += " a" + std::to_string(i) + "=\"1\"";
  many += "/>\n</link>\n</robot>\n";
  EXPECT_THAT(LoadUrdfString(many, ""),
              StatusIs(kInvalid, HasSubstr("<string>: XML element <a> at line 3 has more than 64 "
                                           "attributes (kMaxXmlAttributes)")));
  std::string limit = "<robot name=\"r\"><link name=\"l\"><a";
  for (int i = 0; i < internal::kMaxXmlAttributes; ++i) limit += " a" + std::to_string(i) + "='1'";
  limit += "/></link></robot>";
  EXPECT_TRUE(LoadUrdfString(limit, "").ok());
}

TEST(XmlLimitsTest, TooLargeTextIsRefusedBeforeScanning) {
  // A comment is cheap to scan; the size alone is refused.
  std::string text = "<robot name=\"r\"><link name=\"l\"/><!--";
  text.append(internal::kMaxXmlBytes, ' ');
  text += "--></robot>";
  EXPECT_THAT(LoadUrdfString(text, ""),
              StatusIs(kInvalid, HasSubstr(absl::StrCat("<string>: XML text of ", text.size(),
                                                        " bytes exceeds the limit of 33554432 "
                                                        "bytes (kMaxXmlBytes)"))));
  EXPECT_THAT(ParseSrdfDisabledCollisions(text, "big.srdf"),
              StatusIs(kInvalid, HasSubstr("big.srdf: XML text of")));
}

// `links` links in one chain of revolute joints, each joint mimicking the one before.
std::string ChainUrdf(int links) {
  std::string text = "<robot name=\"chain\">\n";
  for (int i = 0; i < links; ++i) {
    text += "<link name=\"l" + std::to_string(i) + "\"/>\n";
    if (i == 0) continue;
    text += "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"l" +
            std::to_string(i - 1) + "\"/><child link=\"l" + std::to_string(i) +
            "\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
    if (i > 1) text += "<mimic joint=\"j" + std::to_string(i - 1) + "\"/>";
    text += "</joint>\n";
  }
  return text + "</robot>\n";
}

TEST(XmlLimitsTest, LongChainsAreCheckedInLinearTime) {
  // The cycle checks walked every link's parents and every joint's mimic
  // chain from the start: quadratic in a chain. The bound only catches that.
  const std::string text = ChainUrdf(20'000);
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<KinematicTree> tree = LoadUrdfString(text, "");
  ASSERT_TRUE(tree.ok()) << tree.status();
  EXPECT_EQ(tree->links.size(), 20'000u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  // The cycle errors are unchanged.
  std::string cycle = ChainUrdf(4);
  cycle.replace(cycle.find("<mimic joint=\"j1\"/>"), 19, "<mimic joint=\"j3\"/>");
  EXPECT_THAT(LoadUrdfString(cycle, ""),
              StatusIs(kInvalid, HasSubstr("mimic joints form a cycle")));
}

TEST(XmlLimitsTest, RealUrdfsAreFarBelowTheLimits) {
  // configs/ URDFs load; the shared assets' URDFs and SRDFs (some use
  // features the loader refuses, such as floating joints) are scanned.
  UrdfLoadOptions options;
  options.missing_mesh = MissingMeshPolicy::kIgnore;
  int urdfs = 0;
  const fs::path configs = ::automoma::testing::ProjectFile("configs");
  std::vector<fs::path> roots = {configs};
  if (::automoma::testing::HaveSharedAssets())
    roots.push_back(::automoma::testing::SharedAssetsDir());
  for (const fs::path& root : roots) {
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".urdf" && ext != ".srdf") continue;
      SCOPED_TRACE(entry.path().string());
      ++urdfs;
      absl::StatusOr<std::string> text = ReadFile(entry.path(), "XML");
      ASSERT_TRUE(text.ok()) << text.status();
      absl::StatusOr<internal::XmlDocument> doc = internal::ScanXml(*text);
      ASSERT_TRUE(doc.ok()) << doc.status();
      EXPECT_LT(Depth(*doc), 16);  // a real URDF is < 10 deep: the limit is 256
      if (root == configs) {
        absl::StatusOr<KinematicTree> tree = LoadUrdfFile(entry.path().string(), options);
        EXPECT_TRUE(tree.ok()) << tree.status();
      } else if (ext == ".srdf") {
        EXPECT_TRUE(ParseSrdfDisabledCollisions(*text, entry.path().string()).ok());
      }
    }
  }
  EXPECT_GE(urdfs, 8);  // configs/ alone has 8
}

}  // namespace
}  // namespace automoma
