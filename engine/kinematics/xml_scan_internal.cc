#include "engine/kinematics/xml_scan_internal.h"

#include <cstdint>

#include "absl/strings/str_cat.h"

namespace automoma::internal {
namespace {

bool IsNameStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':' ||
         static_cast<unsigned char>(c) >= 0x80;
}
bool IsNameChar(char c) { return IsNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

void AppendUtf8(uint32_t cp, std::string& out) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  absl::StatusOr<XmlDocument> Run() {
    if (text_.size() > kMaxXmlBytes) {
      return absl::InvalidArgumentError(absl::StrCat("XML text of ", text_.size(),
                                                     " bytes exceeds the limit of ", kMaxXmlBytes,
                                                     " bytes (kMaxXmlBytes)"));
    }
    XmlDocument doc;
    std::vector<int> open;  // stack of element indices
    bool root_closed = false;
    if (StartsWith("\xEF\xBB\xBF")) pos_ = 3;  // UTF-8 byte order mark
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c != '<') {
        if (c == '\n') ++line_;
        if (!IsSpace(c) && open.empty()) {
          return Error(root_closed ? "text after the root element"
                                   : "text before the root element");
        }
        ++pos_;
        continue;
      }
      if (StartsWith("<?")) {
        if (!SkipPast("?>")) return Error("unterminated processing instruction");
      } else if (StartsWith("<!--")) {
        if (!SkipPast("-->")) return Error("unterminated comment");
      } else if (StartsWith("<![CDATA[")) {
        if (open.empty()) return Error("CDATA outside the root element");
        if (!SkipPast("]]>")) return Error("unterminated CDATA section");
      } else if (StartsWith("<!")) {
        if (!SkipDeclaration()) return Error("unterminated <! declaration");
      } else if (StartsWith("</")) {
        const int start_line = line_;
        pos_ += 2;
        std::string tag;
        if (!ReadName(tag)) return Error("malformed end tag");
        SkipSpaces();
        if (pos_ >= text_.size() || text_[pos_] != '>') return Error("malformed end tag </" + tag);
        ++pos_;
        if (open.empty()) return ErrorAt(start_line, "end tag </" + tag + "> without a start tag");
        const XmlElement& top = doc.elements[open.back()];
        if (top.tag != tag) {
          return ErrorAt(start_line, absl::StrCat("end tag </", tag, "> does not match <", top.tag,
                                                  "> opened at line ", top.line));
        }
        open.pop_back();
        if (open.empty()) root_closed = true;
      } else {
        XmlElement el;
        el.line = line_;
        ++pos_;
        if (!ReadName(el.tag)) return Error("malformed start tag");
        if (open.empty() && root_closed)
          return ErrorAt(el.line, "a second root element <" + el.tag + ">");
        if (static_cast<int>(open.size()) >= kMaxXmlDepth) {
          return absl::InvalidArgumentError(absl::StrCat("XML nesting depth exceeds ", kMaxXmlDepth,
                                                         " at line ", el.line, " (kMaxXmlDepth)"));
        }
        bool self_closing = false;
        while (true) {
          const bool had_space = SkipSpaces();
          if (pos_ >= text_.size()) return ErrorAt(el.line, "unterminated start tag <" + el.tag);
          if (text_[pos_] == '>') {
            ++pos_;
            break;
          }
          if (StartsWith("/>")) {
            pos_ += 2;
            self_closing = true;
            break;
          }
          if (!had_space) return Error("expected a space between attributes of <" + el.tag + ">");
          if (static_cast<int>(el.attributes.size()) >= kMaxXmlAttributes) {
            return absl::InvalidArgumentError(
                absl::StrCat("XML element <", el.tag, "> at line ", el.line, " has more than ",
                             kMaxXmlAttributes, " attributes (kMaxXmlAttributes)"));
          }
          XmlAttribute attr;
          attr.line = line_;
          if (!ReadName(attr.name)) return Error("malformed attribute in <" + el.tag + ">");
          SkipSpaces();
          if (pos_ >= text_.size() || text_[pos_] != '=') {
            return Error("attribute '" + attr.name + "' of <" + el.tag + "> has no value");
          }
          ++pos_;
          SkipSpaces();
          if (pos_ >= text_.size() || (text_[pos_] != '"' && text_[pos_] != '\'')) {
            return Error("value of attribute '" + attr.name + "' of <" + el.tag +
                         "> is not quoted");
          }
          const char quote = text_[pos_++];
          attr.value_offset = pos_;
          while (pos_ < text_.size() && text_[pos_] != quote) {
            if (text_[pos_] == '<')
              return Error("'<' in the value of attribute '" + attr.name + "'");
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
          }
          if (pos_ >= text_.size())
            return ErrorAt(attr.line, "unterminated value of attribute '" + attr.name + "'");
          attr.value_length = pos_ - attr.value_offset;
          ++pos_;
          auto decoded = Decode(text_.substr(attr.value_offset, attr.value_length), attr.line);
          if (!decoded.ok()) return decoded.status();
          attr.value = *std::move(decoded);
          for (const XmlAttribute& other : el.attributes) {
            if (other.name == attr.name)
              return ErrorAt(attr.line,
                             "duplicate attribute '" + attr.name + "' in <" + el.tag + ">");
          }
          el.attributes.push_back(std::move(attr));
        }
        const int index = static_cast<int>(doc.elements.size());
        el.parent = open.empty() ? -1 : open.back();
        if (el.parent >= 0) doc.elements[el.parent].children.push_back(index);
        doc.elements.push_back(std::move(el));
        if (self_closing) {
          if (open.empty()) root_closed = true;
        } else {
          open.push_back(index);
        }
      }
    }
    if (!open.empty()) {
      const XmlElement& top = doc.elements[open.back()];
      return ErrorAt(top.line, absl::StrCat("element <", top.tag, "> is never closed"));
    }
    if (doc.elements.empty()) return ErrorAt(line_, "no root element");
    return doc;
  }

 private:
  absl::Status Error(absl::string_view what) const { return ErrorAt(line_, what); }
  static absl::Status ErrorAt(int line, absl::string_view what) {
    return absl::InvalidArgumentError(
        absl::StrCat("not well-formed XML: ", what, " (line ", line, ")"));
  }

  bool StartsWith(std::string_view s) const { return text_.substr(pos_, s.size()) == s; }

  // Advances past the next occurrence of `end`, counting lines. False if absent.
  bool SkipPast(std::string_view end) {
    const size_t found = text_.find(end, pos_);
    if (found == std::string_view::npos) return false;
    CountLines(pos_, found + end.size());
    pos_ = found + end.size();
    return true;
  }

  // <!DOCTYPE ...> with an optional [internal subset].
  bool SkipDeclaration() {
    int bracket = 0;
    for (; pos_ < text_.size(); ++pos_) {
      const char c = text_[pos_];
      if (c == '\n') ++line_;
      if (c == '[') ++bracket;
      if (c == ']') --bracket;
      if (c == '>' && bracket <= 0) {
        ++pos_;
        return true;
      }
    }
    return false;
  }

  void CountLines(size_t from, size_t to) {
    for (size_t i = from; i < to; ++i) line_ += text_[i] == '\n';
  }

  bool SkipSpaces() {
    const size_t start = pos_;
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    return pos_ != start;
  }

  bool ReadName(std::string& out) {
    if (pos_ >= text_.size() || !IsNameStart(text_[pos_])) return false;
    const size_t start = pos_;
    while (pos_ < text_.size() && IsNameChar(text_[pos_])) ++pos_;
    out.assign(text_.substr(start, pos_ - start));
    return true;
  }

  absl::StatusOr<std::string> Decode(std::string_view raw, int line) const {
    std::string out;
    out.reserve(raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
      if (raw[i] != '&') {
        out.push_back(raw[i]);
        continue;
      }
      const size_t semi = raw.find(';', i);
      if (semi == std::string_view::npos)
        return ErrorAt(line, "'&' without ';' in an attribute value");
      const std::string_view entity = raw.substr(i + 1, semi - i - 1);
      if (entity == "amp")
        out.push_back('&');
      else if (entity == "lt")
        out.push_back('<');
      else if (entity == "gt")
        out.push_back('>');
      else if (entity == "quot")
        out.push_back('"');
      else if (entity == "apos")
        out.push_back('\'');
      else if (!entity.empty() && entity[0] == '#') {
        uint32_t cp = 0;
        const bool hex = entity.size() > 1 && (entity[1] == 'x' || entity[1] == 'X');
        const std::string_view digits = entity.substr(hex ? 2 : 1);
        if (digits.empty() || digits.size() > 8)
          return ErrorAt(line, "bad character reference &" + std::string(entity) + ";");
        for (char d : digits) {
          int v;
          if (d >= '0' && d <= '9')
            v = d - '0';
          else if (hex && d >= 'a' && d <= 'f')
            v = d - 'a' + 10;
          else if (hex && d >= 'A' && d <= 'F')
            v = d - 'A' + 10;
          else
            return ErrorAt(line, "bad character reference &" + std::string(entity) + ";");
          cp = cp * (hex ? 16 : 10) + static_cast<uint32_t>(v);
        }
        if (cp == 0 || cp > 0x10FFFF)
          return ErrorAt(line, "bad character reference &" + std::string(entity) + ";");
        AppendUtf8(cp, out);
      } else {
        return ErrorAt(line, "unknown entity &" + std::string(entity) + ";");
      }
      i = semi;
    }
    return out;
  }

  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

const XmlAttribute* XmlElement::Find(std::string_view attr_name) const {
  for (const XmlAttribute& a : attributes) {
    if (a.name == attr_name) return &a;
  }
  return nullptr;
}

absl::StatusOr<XmlDocument> ScanXml(std::string_view text) { return Scanner(text).Run(); }

}  // namespace automoma::internal
