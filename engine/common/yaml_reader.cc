#include "engine/common/yaml_reader.h"

#include <cmath>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "engine/common/pose.h"
#include "engine/common/status_macros.h"

namespace automoma {
namespace {

// Debian's Abseil has its own string_view, which StrCat needs.
absl::string_view Sv(std::string_view s) { return absl::string_view(s.data(), s.size()); }

// Absent keys of a const map are "zombie" nodes whose type queries throw;
// these treat them as "not that type".
bool Is(const YAML::Node& node, YAML::NodeType::value type) {
  return node.IsDefined() && node.Type() == type;
}
bool IsScalar(const YAML::Node& node) { return Is(node, YAML::NodeType::Scalar); }
bool IsSequence(const YAML::Node& node) { return Is(node, YAML::NodeType::Sequence); }
bool IsMap(const YAML::Node& node) { return Is(node, YAML::NodeType::Map); }

bool IsBlank(char c) { return c == ' ' || c == '\t'; }

absl::Status LimitError(std::string_view source, int line, std::string_view what) {
  return absl::InvalidArgumentError(
      absl::StrCat(Sv(source), line > 0 ? absl::StrCat(":", line) : std::string(), ": ", Sv(what)));
}

std::string DepthMessage() {
  return absl::StrCat("YAML nesting depth exceeds the limit of ", kMaxYamlDepth,
                      " levels (kMaxYamlDepth)");
}

// An upper bound of the collection nesting of `text`, checked against
// kMaxYamlDepth line by line without recursion, so that yaml-cpp's recursive
// parser never sees a deeper document. It follows YAML's own rules loosely:
// block collections open where a line's indentation grows, at each leading
// "- " / "? " indicator and at a "key:" line; flow collections at each '['
// and '{' outside quoted scalars and comments; block scalar (| >) bodies and
// quoted or flow continuation lines open nothing. Where it is unsure it
// rather counts a level too many. The exact depth is counted again from
// yaml-cpp's events (LimitCounter), and yaml-cpp's own guard (500 levels,
// ~0.5 KB of stack each) stays the backstop for a text this scan misjudges.
absl::Status CheckLexicalDepth(std::string_view text, std::string_view source) {
  struct Open {
    size_t column;
    bool sequence;
  };
  std::vector<Open> block;  // open block collections, innermost last
  int flow = 0;             // open '[' and '{'
  char quote = 0;           // the quote of a scalar continued from an earlier line
  bool block_scalar = false;
  size_t block_scalar_indent = 0;
  bool plain_open = false;  // the last line ended in a plain scalar (it may go on)
  int line = 0;
  const auto too_deep = [&] { return static_cast<int>(block.size()) + flow > kMaxYamlDepth; };
  for (size_t start = 0; start <= text.size();) {
    ++line;
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view l = text.substr(start, end - start);
    start = end + 1;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    size_t indent = 0;
    while (indent < l.size() && IsBlank(l[indent])) ++indent;
    const bool blank = indent == l.size() || l[indent] == '#';
    if (block_scalar) {
      if (blank || indent > block_scalar_indent) continue;
      block_scalar = false;
    }
    if (blank && quote == 0) continue;
    // A line below a plain scalar and indented into it continues the scalar.
    if (plain_open && quote == 0 && flow == 0 && (block.empty() || indent > block.back().column)) {
      continue;
    }
    plain_open = false;
    const bool structure = quote == 0 && flow == 0;
    size_t p = 0;
    if (structure) {
      if (l[0] == '%') continue;  // a directive
      if ((l.substr(0, 3) == "---" || l.substr(0, 3) == "...") &&
          (l.size() == 3 || IsBlank(l[3]))) {
        block.clear();  // a document marker
        p = 3;
        while (p < l.size() && IsBlank(l[p])) ++p;
        if (p == l.size()) continue;
      } else {
        const bool dash = l[indent] == '-' && (indent + 1 == l.size() || IsBlank(l[indent + 1]));
        while (!block.empty() &&
               (block.back().column > indent ||
                (block.back().column == indent && block.back().sequence && !dash))) {
          block.pop_back();
        }
        p = indent;
      }
      // Leading "- " and "? " indicators (and anchors or tags between them)
      // each open a collection at their column.
      while (p < l.size()) {
        if (l[p] == '&' || l[p] == '!') {
          while (p < l.size() && !IsBlank(l[p])) ++p;
        } else if ((l[p] == '-' || l[p] == '?') && (p + 1 == l.size() || IsBlank(l[p + 1]))) {
          const bool sequence = l[p] == '-';
          if (block.empty() || block.back().column < p ||
              (block.back().column == p && sequence && !block.back().sequence)) {
            block.push_back({p, sequence});
            if (too_deep()) return LimitError(source, line, DepthMessage());
          }
          ++p;
        } else {
          break;
        }
        while (p < l.size() && IsBlank(l[p])) ++p;
      }
    }
    const size_t content = p;
    bool key = false;
    bool last_plain = false;                     // the last token is (part of) a plain scalar
    bool value_next = false;                     // the next token is the value of a "key:"
    size_t last_token = std::string_view::npos;  // start of the line's last plain token
    size_t last_end = p;
    for (size_t i = p; i < l.size(); ++i) {
      const char c = l[i];
      if (quote != 0) {
        if (quote == '"' && c == '\\') {
          ++i;
        } else if (c == quote) {
          if (quote == '\'' && i + 1 < l.size() && l[i + 1] == '\'') {
            ++i;  // '' inside a single-quoted scalar
          } else {
            quote = 0;
          }
        }
        last_end = i + 1;
        continue;
      }
      const char prev = i > 0 ? l[i - 1] : ' ';
      const bool token_start =
          i == content || IsBlank(prev) ||
          (flow > 0 && (prev == '[' || prev == '{' || prev == ',' || prev == ':'));
      if (c == '#' && IsBlank(prev)) break;  // a comment
      if (IsBlank(c)) continue;
      // Where a node may begin: in block context only at the line's content or
      // a key's value (a plain scalar may hold " [" or " '"), in flow context
      // at any token.
      const bool node_start = flow > 0 ? token_start : (i == content || value_next);
      value_next = false;
      if (token_start) last_token = i;
      last_end = i + 1;
      last_plain = false;
      if ((c == '&' || c == '!') && node_start) {
        // An anchor or tag: the node itself follows it.
        while (i + 1 < l.size() && !IsBlank(l[i + 1])) ++i;
        last_end = i + 1;
        value_next = true;
      } else if ((c == '\'' || c == '"') && node_start) {
        quote = c;
        last_token = std::string_view::npos;
      } else if ((c == '[' || c == '{') && node_start) {
        ++flow;
        if (too_deep()) return LimitError(source, line, DepthMessage());
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      } else if (c == ':' && structure && flow == 0 && (i + 1 == l.size() || IsBlank(l[i + 1]))) {
        key = true;
        value_next = true;
      } else {
        last_plain = true;
      }
    }
    if (key && (block.empty() || block.back().column < content)) {
      block.push_back({content, false});
      if (too_deep()) return LimitError(source, line, DepthMessage());
    }
    plain_open = quote == 0 && flow == 0 && last_plain;
    // "key: |" or "- >-": the following more indented lines are the scalar's text.
    if (quote == 0 && flow == 0 && last_token != std::string_view::npos &&
        (l[last_token] == '|' || l[last_token] == '>') &&
        l.substr(last_token + 1, last_end - last_token - 1).find_first_not_of("+-0123456789") ==
            std::string_view::npos) {
      block_scalar = true;
      block_scalar_indent = indent;
    }
  }
  return absl::OkStatus();
}

// Counts the nodes of the first document with aliases expanded, its aliases
// and its exact depth from yaml-cpp's parse events, one pass, no tree. A
// limit throws LimitExceeded out of the parser.
class LimitCounter final : public YAML::EventHandler {
 public:
  struct LimitExceeded {
    absl::Status status;
  };

  explicit LimitCounter(std::string_view source) : source_(source) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (++aliases_ > kMaxYamlAliases) {
      Fail(mark, absl::StrCat("YAML alias count exceeds the limit of ", kMaxYamlAliases,
                              " (kMaxYamlAliases)"));
    }
    if (anchor >= sizes_.size() || sizes_[anchor] <= 0) {
      // yaml-cpp accepts "&a [*a]" and builds a node that holds itself.
      Fail(mark, absl::StrCat("YAML alias *", anchor < names_.size() ? names_[anchor] : "?",
                              " refers to a node that contains it"));
    }
    Add(mark, sizes_[anchor]);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }
  void OnAnchor(const YAML::Mark&, const std::string& name) override { pending_name_ = name; }

 private:
  struct Frame {
    YAML::anchor_t anchor;
    int64_t size;  // expanded nodes of this collection, itself included
  };

  [[noreturn]] void Fail(const YAML::Mark& mark, std::string_view what) const {
    throw LimitExceeded{LimitError(source_, mark.line >= 0 ? mark.line + 1 : 0, what)};
  }
  void Count(const YAML::Mark& mark, int64_t nodes) {
    total_ += nodes;
    if (total_ > kMaxYamlExpandedNodes) {
      Fail(mark, absl::StrCat("YAML node count with aliases expanded exceeds the limit of ",
                              kMaxYamlExpandedNodes, " (kMaxYamlExpandedNodes)"));
    }
  }
  void Add(const YAML::Mark& mark, int64_t nodes) {
    Count(mark, nodes);
    if (!stack_.empty()) stack_.back().size += nodes;
  }
  void Name(YAML::anchor_t anchor, int64_t size) {
    if (anchor == YAML::NullAnchor) return;
    if (anchor >= sizes_.size()) {
      sizes_.resize(anchor + 1, 0);
      names_.resize(anchor + 1);
    }
    sizes_[anchor] = size;
    names_[anchor] = pending_name_;
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    Name(anchor, 1);
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (static_cast<int>(stack_.size()) >= kMaxYamlDepth) Fail(mark, DepthMessage());
    Count(mark, 1);   // added to the parent's size with its contents at Close
    Name(anchor, 0);  // open: an alias to it now is a cycle
    stack_.push_back({anchor, 1});
  }
  void Close() {
    const Frame done = stack_.back();
    stack_.pop_back();
    if (done.anchor != YAML::NullAnchor) sizes_[done.anchor] = done.size;
    if (!stack_.empty()) stack_.back().size += done.size;
  }

  std::string_view source_;
  std::vector<Frame> stack_;
  std::vector<int64_t> sizes_;  // by anchor id; 0 while the anchored collection is open
  std::vector<std::string> names_;
  std::string pending_name_;
  int64_t total_ = 0;
  int aliases_ = 0;
};

}  // namespace

absl::Status CheckYamlLimits(std::string_view text, std::string_view source) {
  if (text.size() > kMaxYamlBytes) {
    return LimitError(source, 0,
                      absl::StrCat("YAML text of ", text.size(), " bytes exceeds the limit of ",
                                   kMaxYamlBytes, " bytes (kMaxYamlBytes)"));
  }
  if (absl::Status s = CheckLexicalDepth(text, source); !s.ok()) return s;
  std::istringstream in{std::string(text)};
  LimitCounter counter(source);
  try {
    YAML::Parser parser(in);
    parser.HandleNextDocument(counter);  // YAML::Load reads the first document only
  } catch (const LimitCounter::LimitExceeded& e) {
    return e.status;
  } catch (const YAML::Exception&) {
    // Malformed: ParseYamlText reports yaml-cpp's message for it.
  }
  return absl::OkStatus();
}

absl::StatusOr<YAML::Node> ParseYamlText(std::string_view text, std::string_view source) {
  if (absl::Status s = CheckYamlLimits(text, source); !s.ok()) return s;
  try {
    return YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat(Sv(source), ":", e.mark.line + 1, ": malformed YAML: ", e.msg));
  }
}

absl::StatusOr<YAML::Node> ParseYamlFile(const std::filesystem::path& path, std::string_view what,
                                         const FileResolver* files) {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::filesystem::path resolved, ResolveFile(files, path, what));
  AUTOMOMA_ASSIGN_OR_RETURN(const std::string text, ReadFile(resolved, what));
  return ParseYamlText(text, path.string());
}

int YamlReader::Line(const YAML::Node& node) {
  try {
    if (!node.IsDefined()) return 0;
    const YAML::Mark mark = node.Mark();
    return mark.line >= 0 ? mark.line + 1 : 0;
  } catch (const YAML::Exception&) {
    return 0;  // an invalid (zombie) node has no mark
  }
}

std::string YamlReader::Where(const YAML::Node& node) const {
  const int line = Line(node);
  return line > 0 ? absl::StrCat(source_, ":", line) : source_;
}

absl::Status YamlReader::Error(const YAML::Node& node, std::string_view key,
                               std::string_view problem) const {
  return absl::InvalidArgumentError(
      absl::StrCat(Where(node), ": ", Sv(key), key.empty() ? "" : ": ", Sv(problem)));
}

absl::Status YamlReader::Annotate(const YAML::Node& node, std::string_view key,
                                  const absl::Status& status) const {
  if (status.ok()) return status;
  return absl::Status(status.code(), absl::StrCat(Where(node), ": ", Sv(key),
                                                  key.empty() ? "" : ": ", status.message()));
}

absl::Status YamlReader::CheckMap(const YAML::Node& node, std::string_view key) const {
  return IsMap(node) ? absl::OkStatus() : Error(node, key, "expected a map");
}

absl::Status YamlReader::CheckSequence(const YAML::Node& node, std::string_view key) const {
  return IsSequence(node) ? absl::OkStatus() : Error(node, key, "expected a list");
}

absl::Status YamlReader::CheckKeys(const YAML::Node& map, std::string_view key,
                                   const std::set<std::string>& allowed) const {
  AUTOMOMA_RETURN_IF_ERROR(CheckMap(map, key));
  for (const auto& kv : map) {
    const std::string name = IsScalar(kv.first) ? kv.first.Scalar() : "?";
    if (!allowed.contains(name)) {
      return Error(
          kv.first, key,
          absl::StrCat("unknown key '", name, "' (known: ", absl::StrJoin(allowed, ", "), ")"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<YAML::Node> YamlReader::Required(const YAML::Node& map, std::string_view key,
                                                const std::string& name) const {
  if (IsMap(map)) {
    if (const YAML::Node value = map[name]) return value;
  }
  return Error(map, key, absl::StrCat("missing required key '", name, "'"));
}

std::string YamlReader::Join(std::string_view key, std::string_view name) {
  return key.empty() ? std::string(name) : absl::StrCat(Sv(key), ".", Sv(name));
}

absl::StatusOr<std::string> YamlReader::String(const YAML::Node& node, std::string_view key) const {
  if (!IsScalar(node)) return Error(node, key, "expected a string");
  return node.Scalar();
}

absl::StatusOr<std::string> YamlReader::NonEmptyString(const YAML::Node& node,
                                                       std::string_view key) const {
  if (!IsScalar(node) || node.Scalar().empty())
    return Error(node, key, "expected a non-empty string");
  return node.Scalar();
}

absl::StatusOr<double> YamlReader::Double(const YAML::Node& node, std::string_view key) const {
  if (!IsScalar(node)) return Error(node, key, "expected a number");
  double v = 0;
  if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    return Error(node, key, absl::StrCat("expected a finite number, got '", node.Scalar(), "'"));
  }
  return v;
}

absl::StatusOr<double> YamlReader::Positive(const YAML::Node& node, std::string_view key) const {
  AUTOMOMA_ASSIGN_OR_RETURN(const double v, Double(node, key));
  if (!(v > 0)) return Error(node, key, absl::StrCat("must be > 0, got ", node.Scalar()));
  return v;
}

absl::StatusOr<int> YamlReader::Int(const YAML::Node& node, std::string_view key) const {
  int v = 0;
  if (!IsScalar(node) || !absl::SimpleAtoi(node.Scalar(), &v)) {
    return Error(
        node, key,
        absl::StrCat("expected an integer, got '", IsScalar(node) ? node.Scalar() : "", "'"));
  }
  return v;
}

absl::StatusOr<int> YamlReader::PositiveInt(const YAML::Node& node, std::string_view key) const {
  int v = 0;
  if (!IsScalar(node) || !absl::SimpleAtoi(node.Scalar(), &v) || v < 1) {
    return Error(
        node, key,
        absl::StrCat("must be an integer >= 1, got '", IsScalar(node) ? node.Scalar() : "", "'"));
  }
  return v;
}

absl::StatusOr<uint64_t> YamlReader::Uint64(const YAML::Node& node, std::string_view key) const {
  uint64_t v = 0;
  if (!IsScalar(node) || !absl::SimpleAtoi(node.Scalar(), &v)) {
    return Error(node, key,
                 absl::StrCat("expected an unsigned 64-bit integer, got '",
                              IsScalar(node) ? node.Scalar() : "", "'"));
  }
  return v;
}

absl::StatusOr<bool> YamlReader::Bool(const YAML::Node& node, std::string_view key,
                                      bool yaml11_spellings) const {
  if (IsScalar(node)) {
    if (node.Scalar() == "true" || node.Scalar() == "false") return node.Scalar() == "true";
    bool v = false;
    if (yaml11_spellings && YAML::convert<bool>::decode(node, v)) return v;
  }
  return Error(node, key, "expected true or false");
}

absl::StatusOr<std::vector<double>> YamlReader::Doubles(const YAML::Node& node,
                                                        std::string_view key, int size) const {
  if (!IsSequence(node)) return Error(node, key, "expected a list of numbers");
  if (size >= 0 && static_cast<int>(node.size()) != size) {
    return Error(node, key, absl::StrCat("expected ", size, " numbers, found ", node.size()));
  }
  std::vector<double> out;
  out.reserve(node.size());
  for (const YAML::Node& e : node) {
    AUTOMOMA_ASSIGN_OR_RETURN(const double v, Double(e, key));
    out.push_back(v);
  }
  return out;
}

absl::StatusOr<Eigen::Vector3d> YamlReader::Vector3(const YAML::Node& node,
                                                    std::string_view key) const {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<double> v, Doubles(node, key, 3));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

absl::StatusOr<std::pair<double, double>> YamlReader::Range(const YAML::Node& node,
                                                            std::string_view key) const {
  AUTOMOMA_ASSIGN_OR_RETURN(const std::vector<double> v, Doubles(node, key, 2));
  if (v[0] > v[1]) return Error(node, key, absl::StrCat("lower ", v[0], " > upper ", v[1]));
  return std::make_pair(v[0], v[1]);
}

absl::StatusOr<std::map<std::string, double>> YamlReader::DoubleMap(const YAML::Node& node,
                                                                    std::string_view key) const {
  std::map<std::string, double> out;
  if (node.IsDefined() && node.IsNull()) return out;
  if (!IsMap(node)) return Error(node, key, "expected a map of name to number");
  for (const auto& kv : node) {
    AUTOMOMA_ASSIGN_OR_RETURN(const std::string name, NonEmptyString(kv.first, key));
    AUTOMOMA_ASSIGN_OR_RETURN(out[name], Double(kv.second, Join(key, name)));
  }
  return out;
}

absl::StatusOr<Eigen::Isometry3d> YamlReader::XyzRpyPose(const YAML::Node& map,
                                                         std::string_view key) const {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  if (IsMap(map) && map["xyz"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(xyz, Vector3(map["xyz"], Join(key, "xyz")));
  }
  if (IsMap(map) && map["rpy"]) {
    AUTOMOMA_ASSIGN_OR_RETURN(rpy, Vector3(map["rpy"], Join(key, "rpy")));
  }
  return PoseFromXyzRpy(xyz, rpy);
}

}  // namespace automoma
