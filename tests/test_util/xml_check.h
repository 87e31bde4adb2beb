#pragma once
// A deliberately small XML well-formedness checker and tree builder for the
// SVG tests: the XML declaration, comments, elements with quoted attributes and
// character data. It rejects what an XML parser would reject in that subset:
// unbalanced or mismatched tags, a raw '<' or unescaped '&' in text or
// attribute values, unknown entities, duplicate attributes, bad names, more
// than one root element, and anything else (DOCTYPE, CDATA, processing
// instructions after the declaration) because the library never writes it.

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtmpc::plot::testing {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;  ///< values with entities resolved
  std::string text;                               ///< direct character data, resolved
  std::vector<XmlElement> children;

  /// The attribute's value, or "" if absent.
  std::string attr(const std::string& key) const;
  /// All descendants (depth first, not including this element) named `name`.
  std::vector<const XmlElement*> find_all(std::string_view name) const;
  /// Descendants named `name` whose class attribute is `cls`.
  std::vector<const XmlElement*> find_all(std::string_view name, std::string_view cls) const;
  /// Text of this element and all its descendants, concatenated.
  std::string all_text() const;
};

struct XmlParseResult {
  bool ok = false;
  std::string error;  ///< with the byte offset, when !ok
  XmlElement root;
};

XmlParseResult parse_xml(std::string_view document);

/// Parses an SVG points attribute "x,y x,y ..."; returns false on any syntax
/// error.
bool parse_points(std::string_view points, std::vector<std::pair<double, double>>* out);

}  // namespace dtmpc::plot::testing
