#include "test_util/xml_check.h"

#include <charconv>
#include <cstdint>

namespace dtmpc::plot::testing {
namespace {

bool name_start(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
}
bool name_char(char c) { return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.'; }
bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

void append_utf8(std::uint32_t cp, std::string* out) {
  if (cp < 0x80) {
    *out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    *out += static_cast<char>(0xC0 | (cp >> 6));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    *out += static_cast<char>(0xE0 | (cp >> 12));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    *out += static_cast<char>(0xF0 | (cp >> 18));
    *out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    *out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    *out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

class Parser {
 public:
  explicit Parser(std::string_view doc) : s_(doc) {}

  XmlParseResult run() {
    XmlParseResult result;
    if (s_.substr(0, 5) == "<?xml") {
      const std::size_t end = s_.find("?>");
      if (end == std::string_view::npos) return fail("unterminated XML declaration");
      i_ = end + 2;
    }
    if (!skip_misc()) return fail(error_);
    if (i_ >= s_.size() || s_[i_] != '<') return fail("expected the root element");
    if (!element(&result.root)) return fail(error_);
    if (!skip_misc()) return fail(error_);
    if (i_ != s_.size()) return fail("content after the root element");
    result.ok = true;
    return result;
  }

 private:
  XmlParseResult fail(const std::string& why) {
    XmlParseResult r;
    r.error = why + " at byte " + std::to_string(i_);
    return r;
  }
  bool error(const std::string& why) {
    error_ = why;
    return false;
  }

  // Whitespace and comments between top-level constructs.
  bool skip_misc() {
    while (i_ < s_.size()) {
      if (space(s_[i_])) {
        ++i_;
      } else if (s_.substr(i_, 4) == "<!--") {
        if (!comment()) return false;
      } else {
        break;
      }
    }
    return true;
  }

  bool comment() {
    const std::size_t end = s_.find("-->", i_ + 4);
    if (end == std::string_view::npos) return error("unterminated comment");
    if (s_.substr(i_ + 4, end - i_ - 4).find("--") != std::string_view::npos) {
      return error("'--' inside a comment");
    }
    i_ = end + 3;
    return true;
  }

  bool name(std::string* out) {
    if (i_ >= s_.size() || !name_start(s_[i_])) return error("expected a name");
    const std::size_t b = i_;
    while (i_ < s_.size() && name_char(s_[i_])) ++i_;
    *out = std::string(s_.substr(b, i_ - b));
    return true;
  }

  // Resolves the reference starting at s_[i_] == '&'.
  bool reference(std::string* out) {
    const std::size_t end = s_.find(';', i_);
    if (end == std::string_view::npos || end - i_ > 12) return error("unterminated '&' reference");
    const std::string_view ref = s_.substr(i_ + 1, end - i_ - 1);
    if (ref == "amp") {
      *out += '&';
    } else if (ref == "lt") {
      *out += '<';
    } else if (ref == "gt") {
      *out += '>';
    } else if (ref == "quot") {
      *out += '"';
    } else if (ref == "apos") {
      *out += '\'';
    } else if (ref.size() >= 2 && ref[0] == '#') {
      const bool hex = ref[1] == 'x';
      const std::string_view digits = ref.substr(hex ? 2 : 1);
      std::uint32_t cp = 0;
      const auto r =
          std::from_chars(digits.data(), digits.data() + digits.size(), cp, hex ? 16 : 10);
      if (digits.empty() || r.ptr != digits.data() + digits.size() || cp == 0 || cp > 0x10FFFF) {
        return error("bad character reference");
      }
      append_utf8(cp, out);
    } else {
      return error("unknown entity '&" + std::string(ref) + ";'");
    }
    i_ = end + 1;
    return true;
  }

  bool element(XmlElement* e) {
    ++i_;  // '<'
    if (!name(&e->name)) return false;
    for (;;) {
      const std::size_t before = i_;
      while (i_ < s_.size() && space(s_[i_])) ++i_;
      if (i_ >= s_.size()) return error("unterminated start tag <" + e->name);
      if (s_[i_] == '/') {
        if (s_.substr(i_, 2) != "/>") return error("stray '/' in <" + e->name);
        i_ += 2;
        return true;
      }
      if (s_[i_] == '>') {
        ++i_;
        break;
      }
      if (i_ == before) return error("attributes must be separated by whitespace");
      std::string key;
      if (!name(&key)) return false;
      while (i_ < s_.size() && space(s_[i_])) ++i_;
      if (i_ >= s_.size() || s_[i_] != '=') return error("expected '=' after " + key);
      ++i_;
      while (i_ < s_.size() && space(s_[i_])) ++i_;
      if (i_ >= s_.size() || (s_[i_] != '"' && s_[i_] != '\'')) {
        return error("attribute " + key + " is not quoted");
      }
      const char quote = s_[i_++];
      std::string value;
      while (i_ < s_.size() && s_[i_] != quote) {
        if (s_[i_] == '<') return error("raw '<' in attribute " + key);
        if (s_[i_] == '&') {
          if (!reference(&value)) return false;
        } else {
          value += s_[i_++];
        }
      }
      if (i_ >= s_.size()) return error("unterminated attribute " + key);
      ++i_;
      if (!e->attributes.emplace(key, value).second) return error("duplicate attribute " + key);
    }
    // Content.
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '&') {
        if (!reference(&e->text)) return false;
      } else if (c != '<') {
        e->text += c;
        ++i_;
      } else if (s_.substr(i_, 4) == "<!--") {
        if (!comment()) return false;
      } else if (s_.substr(i_, 2) == "</") {
        i_ += 2;
        std::string closing;
        if (!name(&closing)) return false;
        while (i_ < s_.size() && space(s_[i_])) ++i_;
        if (i_ >= s_.size() || s_[i_] != '>') return error("unterminated end tag");
        ++i_;
        if (closing != e->name) return error("</" + closing + "> closes <" + e->name + ">");
        return true;
      } else if (s_.substr(i_, 2) == "<!" || s_.substr(i_, 2) == "<?") {
        return error("unsupported markup");
      } else {
        e->children.emplace_back();
        if (!element(&e->children.back())) return false;
      }
    }
    return error("<" + e->name + "> is never closed");
  }

  std::string_view s_;
  std::size_t i_ = 0;
  std::string error_;
};

void collect(const XmlElement& e, std::string_view name, std::string_view cls,
             std::vector<const XmlElement*>* out) {
  for (const XmlElement& c : e.children) {
    if (c.name == name && (cls.empty() || c.attr("class") == cls)) out->push_back(&c);
    collect(c, name, cls, out);
  }
}

}  // namespace

std::string XmlElement::attr(const std::string& key) const {
  const auto it = attributes.find(key);
  return it == attributes.end() ? std::string() : it->second;
}

std::vector<const XmlElement*> XmlElement::find_all(std::string_view element_name) const {
  return find_all(element_name, {});
}

std::vector<const XmlElement*> XmlElement::find_all(std::string_view element_name,
                                                    std::string_view cls) const {
  std::vector<const XmlElement*> out;
  collect(*this, element_name, cls, &out);
  return out;
}

std::string XmlElement::all_text() const {
  std::string s = text;
  for (const XmlElement& c : children) s += c.all_text();
  return s;
}

XmlParseResult parse_xml(std::string_view document) { return Parser(document).run(); }

bool parse_points(std::string_view points, std::vector<std::pair<double, double>>* out) {
  out->clear();
  std::size_t i = 0;
  auto number = [&](double* v) {
    const auto r = std::from_chars(points.data() + i, points.data() + points.size(), *v);
    if (r.ec != std::errc()) return false;
    i = static_cast<std::size_t>(r.ptr - points.data());
    return true;
  };
  while (i < points.size()) {
    double x = 0.0;
    double y = 0.0;
    if (!number(&x)) return false;
    if (i >= points.size() || points[i] != ',') return false;
    ++i;
    if (!number(&y)) return false;
    out->emplace_back(x, y);
    if (i < points.size()) {
      if (points[i] != ' ') return false;
      ++i;
    }
  }
  return !out->empty();
}

}  // namespace dtmpc::plot::testing
