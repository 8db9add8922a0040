#pragma once
// Internal: a small, line-aware XML scanner used by the URDF loader to find
// the line of every element and attribute (urdfdom reports none) and to
// pre-sanitize flaws other tools accept. It checks well-formedness (matched
// tags, quoted attributes, terminated comments/CDATA/PIs) but not DTDs or
// namespaces, and it decodes the five predefined entities and numeric
// character references in attribute values. O(text size).

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"

namespace automoma::internal {

struct XmlAttribute {
  std::string name;
  std::string value;        // entity-decoded
  size_t value_offset = 0;  // offset of the raw value (inside the quotes) in the text
  size_t value_length = 0;  // length of the raw value
  int line = 0;             // 1-based
};

struct XmlElement {
  std::string tag;
  int line = 0;     // 1-based line of the '<' that opens the element
  int parent = -1;  // index into XmlDocument::elements, -1 for the root
  std::vector<XmlAttribute> attributes;
  std::vector<int> children;  // indices, in document order

  /// The attribute named `name`, or nullptr.
  const XmlAttribute* Find(std::string_view name) const;
};

struct XmlDocument {
  std::vector<XmlElement> elements;  // document order; elements[0] is the root
};

// ---- Limits -------------------------------------------------------------------
// ScanXml runs before urdfdom, whose TinyXML parses (and frees) elements
// recursively, about 130 bytes of stack per level, and in time quadratic in
// the depth and in the attributes of one element (30,000 levels: 10 s). A real
// URDF or SRDF is < 10 levels deep, < 10 attributes per element and a few MB
// at most: the limits are far above that and far below the trouble.

/// Largest XML text accepted, in bytes.
inline constexpr size_t kMaxXmlBytes = size_t{32} << 20;  // 32 MiB
/// Deepest element nesting accepted (the root is level 1).
inline constexpr int kMaxXmlDepth = 256;
/// Most attributes of one element.
inline constexpr int kMaxXmlAttributes = 64;

/// Scans `text`, without recursion and in time linear in its size. Errors
/// (InvalidArgument): "not well-formed XML: ... (line N)"; over a limit,
/// "XML text of N bytes exceeds the limit of M bytes (kMaxXmlBytes)",
/// "XML nesting depth exceeds 256 at line N (kMaxXmlDepth)" and
/// "XML element <tag> at line N has more than 64 attributes (kMaxXmlAttributes)".
absl::StatusOr<XmlDocument> ScanXml(std::string_view text);

}  // namespace automoma::internal
