// SVG text helpers (svg_text.h).

#include "svg_text.h"

#include <algorithm>

#include "dtmpc/plot/format.h"

namespace dtmpc::plot::internal {

std::string px(double v) {
  std::string s = format_fixed(v, 2);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string num(double v) { return format_number(v, 4); }

std::string attr(std::string_view name, std::string_view value) {
  std::string s = " ";
  s += name;
  s += "=\"";
  s += xml_escape(value);
  s += '"';
  return s;
}

std::string paint(const std::string& color) { return color.empty() ? std::string("none") : color; }

std::string dash_array(double width) {
  return num(std::max(6.0, 3.0 * width)) + "," + num(std::max(4.0, 2.0 * width));
}

const char* anchor_name(TextAnchor a) {
  switch (a) {
    case TextAnchor::kMiddle:
      return "middle";
    case TextAnchor::kEnd:
      return "end";
    case TextAnchor::kStart:
      break;
  }
  return "start";
}

std::string text_element(double x, double y, std::string_view text, const char* anchor,
                         std::string_view extra) {
  std::string s = "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" text-anchor=\"" + anchor + "\"";
  s += extra;
  s += ">" + xml_escape(text) + "</text>\n";
  return s;
}

}  // namespace dtmpc::plot::internal
