#include "dtmpc/plot/svg_plot.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "dtmpc/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

namespace dtmpc::plot {
namespace {

// Largest data magnitude that takes part in automatic ranges [data units].
constexpr double kMaxMagnitude = 1e300;
// Narrowest range width that is not treated as degenerate.
constexpr double kMinSpan = 1e-200;
constexpr double kRelativeMinSpan = 1e-12;
// Geometry is clipped numerically to the axes widened by this many axis
// lengths on every side, far outside the clip path but bounded in pixels.
constexpr long double kGuard = 4.0L;

constexpr int kMinWidthPx = 160;
constexpr int kMinHeightPx = 120;
constexpr double kFontPx = 11.0;
constexpr double kCharWidth = 0.62;  // average glyph advance / font size (sans-serif)
constexpr double kTickLengthPx = 5.0;
constexpr int kEllipseVertices = 96;
constexpr double kMapMargin = 0.03;  // equal-aspect automatic ranges: data extent + 3 %

constexpr const char* kFontFamily = "DejaVu Sans, Helvetica, Arial, sans-serif";
constexpr const char* kReplacement = "\xEF\xBF\xBD";  // U+FFFD

std::string non_finite_text(double value) {
  if (std::isnan(value)) return "nan";
  return value > 0 ? "inf" : "-inf";
}

// 10^e as a double; exact for 0 <= e <= 22.
double pow10(int e) {
  static constexpr std::array<double, 23> kExact = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                    1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                    1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  if (e >= 0 && e <= 22) return kExact[static_cast<std::size_t>(e)];
  return std::pow(10.0, e);
}

// Number of UTF-8 code points (bytes that are not continuation bytes).
std::size_t code_points(std::string_view s) {
  return static_cast<std::size_t>(std::count_if(
      s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

double text_width_px(std::string_view s, double font_px) {
  return static_cast<double>(code_points(s)) * kCharWidth * font_px;
}

// A nice step m * 10^k with m in {1, 2, 5}: the smallest one >= raw.
struct NiceStep {
  int m = 1;
  int k = 0;
  double value() const { return static_cast<double>(m) * pow10(k); }
};

NiceStep nice_step(long double raw) {
  int k = static_cast<int>(std::floor(std::log10(raw)));
  long double f = raw / static_cast<long double>(std::pow(10.0L, k));
  if (f < 1.0L) {  // log10 rounding
    --k;
    f *= 10.0L;
  } else if (f >= 10.0L) {
    ++k;
    f /= 10.0L;
  }
  constexpr long double kSlack = 1e-9L;
  if (f <= 1.0L + kSlack) return {1, k};
  if (f <= 2.0L + kSlack) return {2, k};
  if (f <= 5.0L + kSlack) return {5, k};
  return {1, k + 1};
}

// i * m * 10^k, rounded once to the nearest double for |k| <= 22.
double tick_value(std::int64_t i, const NiceStep& s) {
  const double n = static_cast<double>(i * s.m);
  return s.k >= 0 ? n * pow10(s.k) : n / pow10(-s.k);
}

void fill_labels(AxisScale* axis) {
  const double magnitude = std::max(std::abs(axis->min), std::abs(axis->max));
  axis->labels.clear();
  for (double t : axis->ticks) axis->labels.push_back(tick_label(t, axis->step, magnitude));
}

// Ticks of step `s` inside [lo, hi]; falls back to the two bounds when the
// step cannot resolve the range (absurd magnitudes).
AxisScale axis_with_ticks(double lo, double hi, const NiceStep& s, bool widen) {
  AxisScale axis;
  axis.min = lo;
  axis.max = hi;
  axis.step = s.value();
  constexpr long double kEps = 1e-9L;
  const long double step = static_cast<long double>(s.m) * std::pow(10.0L, s.k);
  const long double first = static_cast<long double>(lo) / step;
  const long double last = static_cast<long double>(hi) / step;
  bool ok = std::isfinite(axis.step) && std::abs(first) < 1e15L && std::abs(last) < 1e15L;
  if (ok) {
    const auto i0 =
        static_cast<std::int64_t>(widen ? std::floor(first + kEps) : std::ceil(first - kEps));
    const auto i1 =
        static_cast<std::int64_t>(widen ? std::ceil(last - kEps) : std::floor(last + kEps));
    for (std::int64_t i = i0; i <= i1 && ok; ++i) {
      const double t = tick_value(i, s);
      ok = std::isfinite(t) && (axis.ticks.empty() || t > axis.ticks.back());
      axis.ticks.push_back(t);
    }
    ok = ok && !axis.ticks.empty();
    if (ok && widen) {
      // The range is exactly [first tick, last tick]; data up to 1e-9 of a
      // step beyond them (rounding noise) does not add a tick.
      axis.min = axis.ticks.front();
      axis.max = axis.ticks.back();
      ok = axis.ticks.size() >= 2;
    }
  }
  if (!ok) {
    axis.min = lo;
    axis.max = hi;
    axis.step = hi - lo;
    axis.ticks = {lo, hi};
  }
  fill_labels(&axis);
  return axis;
}

int clamp_target(int target) { return std::clamp(target, 2, 20); }

// The next smaller nice step.
NiceStep smaller(const NiceStep& s) {
  if (s.m == 1) return {5, s.k - 1};
  return {s.m == 5 ? 2 : 1, s.k};
}

// Ticks inside [lo, hi] (lo < hi assumed), no widening: of the nice step for
// target_ticks and the next smaller one, the one whose tick count inside the
// range is closest to the target (the larger on a tie).
AxisScale axis_within(double lo, double hi, int target) {
  target = clamp_target(target);
  const long double raw =
      (static_cast<long double>(hi) - lo) / static_cast<long double>(target - 1);
  const NiceStep big = nice_step(raw);
  const NiceStep small = smaller(big);
  auto count = [&](const NiceStep& st) {
    const long double step = static_cast<long double>(st.m) * std::pow(10.0L, st.k);
    return std::floor(hi / step + 1e-9L) - std::ceil(lo / step - 1e-9L) + 1.0L;
  };
  const long double miss_big = std::abs(count(big) - target);
  const long double miss_small = std::abs(count(small) - target);
  return axis_with_ticks(lo, hi, miss_small < miss_big ? small : big, /*widen=*/false);
}

bool usable_span(double lo, double hi) {
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  return hi - lo > std::max(kRelativeMinSpan * magnitude, kMinSpan);
}

void check_range(double min, double max, const char* what) {
  if (!std::isfinite(min) || !std::isfinite(max) || std::abs(min) > kMaxMagnitude ||
      std::abs(max) > kMaxMagnitude || !(min < max) || !usable_span(min, max)) {
    throw std::invalid_argument(std::string(what) +
                                ": need finite min < max with |min|, |max| <= 1e300 "
                                "and a width above 1e-12 of their magnitude (got " +
                                format_number(min, 17) + ", " + format_number(max, 17) + ")");
  }
}

// Style numbers end up in the SVG, so they must be finite.
void check_style_number(double v, bool positive, const char* what, const char* field) {
  if (!std::isfinite(v) || v < 0.0 || (positive && v == 0.0)) {
    throw std::invalid_argument(std::string(what) + ": " + field + " must be finite and " +
                                (positive ? "positive" : "non-negative") + ", got " +
                                format_number(v, 6));
  }
}

void check_opacity(double opacity, const char* what) {
  if (!(opacity >= 0.0 && opacity <= 1.0)) {
    throw std::invalid_argument(std::string(what) + ": opacity must be in [0, 1], got " +
                                format_number(opacity, 6));
  }
}

// ---------------------------------------------------------------------------
// Geometry in normalised axes coordinates: u = 0..1 left..right, v = 0..1
// bottom..top. long double keeps |u|, |v| finite for every finite double.

struct UV {
  long double u = 0.0L;
  long double v = 0.0L;
};

constexpr long double kGuardLo = -kGuard;
constexpr long double kGuardHi = 1.0L + kGuard;

bool in_guard(const UV& p) {
  return p.u >= kGuardLo && p.u <= kGuardHi && p.v >= kGuardLo && p.v <= kGuardHi;
}

// Liang-Barsky: clips segment a-b to the guard box; false if nothing is left.
bool clip_segment(UV* a, UV* b) {
  const long double du = b->u - a->u;
  const long double dv = b->v - a->v;
  long double t0 = 0.0L;
  long double t1 = 1.0L;
  const std::array<long double, 4> p = {-du, du, -dv, dv};
  const std::array<long double, 4> q = {a->u - kGuardLo, kGuardHi - a->u, a->v - kGuardLo,
                                        kGuardHi - a->v};
  for (std::size_t i = 0; i < 4; ++i) {
    if (p[i] == 0.0L) {
      if (q[i] < 0.0L) return false;
      continue;
    }
    const long double r = q[i] / p[i];
    if (p[i] < 0.0L) {
      if (r > t1) return false;
      t0 = std::max(t0, r);
    } else {
      if (r < t0) return false;
      t1 = std::min(t1, r);
    }
  }
  const UV start{a->u + t0 * du, a->v + t0 * dv};
  const UV end{a->u + t1 * du, a->v + t1 * dv};
  *a = start;
  *b = end;
  return true;
}

// Splits a polyline into the runs that lie inside the guard box.
std::vector<std::vector<UV>> clip_polyline(const std::vector<UV>& run) {
  std::vector<std::vector<UV>> out;
  if (std::all_of(run.begin(), run.end(), in_guard)) {
    out.push_back(run);
    return out;
  }
  std::vector<UV> current;
  auto flush = [&] {
    if (!current.empty()) out.push_back(std::move(current));
    current.clear();
  };
  if (run.size() == 1) return out;  // a single point outside the guard box
  for (std::size_t i = 0; i + 1 < run.size(); ++i) {
    UV a = run[i];
    UV b = run[i + 1];
    if (!clip_segment(&a, &b)) {
      flush();
      continue;
    }
    const bool entered = a.u != run[i].u || a.v != run[i].v;
    if (entered || current.empty()) {
      flush();
      current.push_back(a);
    }
    current.push_back(b);
    if (b.u != run[i + 1].u || b.v != run[i + 1].v) flush();
  }
  flush();
  return out;
}

// Sutherland-Hodgman: clips a polygon to the guard box.
std::vector<UV> clip_polygon(std::vector<UV> poly) {
  if (std::all_of(poly.begin(), poly.end(), in_guard)) return poly;
  // Edge e: 0 u >= lo, 1 u <= hi, 2 v >= lo, 3 v <= hi.
  auto inside = [](const UV& p, int e) {
    switch (e) {
      case 0:
        return p.u >= kGuardLo;
      case 1:
        return p.u <= kGuardHi;
      case 2:
        return p.v >= kGuardLo;
      default:
        return p.v <= kGuardHi;
    }
  };
  auto intersect = [](const UV& a, const UV& b, int e) {
    const bool vertical = e < 2;
    const long double bound = (e % 2 == 0) ? kGuardLo : kGuardHi;
    const long double t = vertical ? (bound - a.u) / (b.u - a.u) : (bound - a.v) / (b.v - a.v);
    return UV{a.u + t * (b.u - a.u), a.v + t * (b.v - a.v)};
  };
  for (int e = 0; e < 4 && !poly.empty(); ++e) {
    std::vector<UV> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const UV& cur = poly[i];
      const UV& prev = poly[(i + poly.size() - 1) % poly.size()];
      const bool cur_in = inside(cur, e);
      const bool prev_in = inside(prev, e);
      if (cur_in) {
        if (!prev_in) out.push_back(intersect(prev, cur, e));
        out.push_back(cur);
      } else if (prev_in) {
        out.push_back(intersect(prev, cur, e));
      }
    }
    poly = std::move(out);
  }
  return poly;
}

// ---------------------------------------------------------------------------
// SVG text helpers

// Pixel coordinate with at most two decimals, no trailing zeros, never "-0".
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
                         std::string_view extra = {}) {
  std::string s = "<text x=\"" + px(x) + "\" y=\"" + px(y) + "\" text-anchor=\"" + anchor + "\"";
  s += extra;
  s += ">" + xml_escape(text) + "</text>\n";
  return s;
}

std::string axis_title(const std::string& label, const std::string& unit) {
  if (unit.empty()) return label;
  return label + " [" + unit + "]";
}

bool is_xml_name(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(s.front())) return false;
  return std::all_of(s.begin(), s.end(),
                     [&](char c) { return alpha(c) || digit(c) || c == '-' || c == '.'; });
}

// Extent of the drawable data along one axis.
struct Extent {
  bool valid = false;
  double min = 0.0;
  double max = 0.0;
  void add(double v) {
    if (!std::isfinite(v)) return;
    v = std::clamp(v, -kMaxMagnitude, kMaxMagnitude);
    if (!valid) {
      min = max = v;
      valid = true;
    } else {
      min = std::min(min, v);
      max = std::max(max, v);
    }
  }
};

bool finite2(double a, double b) { return std::isfinite(a) && std::isfinite(b); }

}  // namespace

// ---------------------------------------------------------------------------
// Colours and numbers

std::string_view palette_color(std::size_t index) {
  static constexpr std::array<std::string_view, kPaletteSize> kCycle = {
      okabe_ito::kBlue,          okabe_ito::kVermillion, okabe_ito::kBluishGreen,
      okabe_ito::kReddishPurple, okabe_ito::kOrange,     okabe_ito::kSkyBlue,
      okabe_ito::kBlack,         okabe_ito::kYellow};
  return kCycle[index % kPaletteSize];
}

std::string format_number(double value, int significant) {
  if (!std::isfinite(value)) return non_finite_text(value);
  if (value == 0.0) return "0";
  significant = std::clamp(significant, 1, 17);
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value,
                                 std::chars_format::scientific, significant - 1);
  const std::string_view sci(buf.data(), static_cast<std::size_t>(res.ptr - buf.data()));
  const bool negative = sci.front() == '-';
  const std::size_t e_pos = sci.find('e');
  std::string digits;
  for (char c : sci.substr(0, e_pos)) {
    if (c >= '0' && c <= '9') digits += c;
  }
  int exponent = 0;
  std::from_chars(sci.data() + e_pos + 1 + (sci[e_pos + 1] == '+' ? 1 : 0), sci.data() + sci.size(),
                  exponent);
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  if (digits == "0") return "0";

  std::string out = negative ? "-" : "";
  if (exponent >= -4 && exponent <= 5) {
    if (exponent >= 0) {
      const auto int_digits = static_cast<std::size_t>(exponent) + 1;
      if (digits.size() <= int_digits) {
        out += digits + std::string(int_digits - digits.size(), '0');
      } else {
        out += digits.substr(0, int_digits) + "." + digits.substr(int_digits);
      }
    } else {
      out += "0." + std::string(static_cast<std::size_t>(-exponent - 1), '0') + digits;
    }
  } else {
    out += digits.substr(0, 1);
    if (digits.size() > 1) out += "." + digits.substr(1);
    out += "e" + std::to_string(exponent);
  }
  return out;
}

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return non_finite_text(value);
  decimals = std::clamp(decimals, 0, 17);
  std::array<char, 512> buf{};
  const auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::fixed, decimals);
  std::string s(buf.data(), res.ptr);
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      switch (c) {
        case '&':
          out += "&amp;";
          break;
        case '<':
          out += "&lt;";
          break;
        case '>':
          out += "&gt;";
          break;
        case '"':
          out += "&quot;";
          break;
        case '\'':
          out += "&apos;";
          break;
        default:
          if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
            out += kReplacement;
          } else {
            out += static_cast<char>(c);
          }
      }
      ++i;
      continue;
    }
    // Multi-byte UTF-8: validate length, continuation bytes, overlong forms,
    // surrogates, the range and the XML non-characters U+FFFE, U+FFFF.
    std::size_t len = 0;
    std::uint32_t cp = 0;
    std::uint32_t min_cp = 0;
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      cp = c & 0x1F;
      min_cp = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      cp = c & 0x0F;
      min_cp = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      cp = c & 0x07;
      min_cp = 0x10000;
    }
    bool ok = len != 0 && i + len <= text.size();
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + k]);
      ok = (cc & 0xC0) == 0x80;
      cp = (cp << 6) | (cc & 0x3F);
    }
    ok = ok && cp >= min_cp && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF) && cp != 0xFFFE &&
         cp != 0xFFFF;
    if (ok) {
      out.append(text.substr(i, len));
      i += len;
    } else {
      out += kReplacement;
      ++i;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------
// Axes

AxisScale nice_axis(double data_min, double data_max, int target_ticks) {
  if (!std::isfinite(data_min) || !std::isfinite(data_max)) {
    data_min = 0.0;
    data_max = 1.0;
  }
  if (data_min > data_max) std::swap(data_min, data_max);
  data_min = std::clamp(data_min, -kMaxMagnitude, kMaxMagnitude);
  data_max = std::clamp(data_max, -kMaxMagnitude, kMaxMagnitude);
  if (!usable_span(data_min, data_max)) {
    const double centre = 0.5 * (data_min + data_max);
    double half = 0.1 * std::abs(centre);
    if (half < kMinSpan) half = 1.0;
    data_min = centre - half;
    data_max = centre + half;
  }
  const long double raw = (static_cast<long double>(data_max) - data_min) /
                          static_cast<long double>(clamp_target(target_ticks) - 1);
  return axis_with_ticks(data_min, data_max, nice_step(raw), /*widen=*/true);
}

AxisScale fixed_axis(double min, double max, int target_ticks) {
  if (min > max) std::swap(min, max);
  check_range(min, max, "fixed_axis");
  return axis_within(min, max, target_ticks);
}

std::string tick_label(double value, double step, double axis_magnitude) {
  if (axis_magnitude >= 1e6 || (axis_magnitude > 0.0 && axis_magnitude < 1e-4)) {
    // Enough significant digits to tell neighbouring ticks apart.
    const double digits = std::floor(std::log10(std::max(std::abs(value), step))) -
                          std::floor(std::log10(step)) + 1.0;
    return format_number(value, static_cast<int>(std::clamp(digits, 1.0, 15.0)));
  }
  const int decimals = step > 0.0 && std::isfinite(step)
                           ? std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)))
                           : 0;
  return format_fixed(value, decimals);
}

// ---------------------------------------------------------------------------
// Figure: configuration and elements

Figure& Figure::set_title(std::string title) {
  title_ = std::move(title);
  return *this;
}

Figure& Figure::set_x_label(std::string label, std::string unit) {
  x_label_ = axis_title(label, unit);
  return *this;
}

Figure& Figure::set_y_label(std::string label, std::string unit) {
  y_label_ = axis_title(label, unit);
  return *this;
}

Figure& Figure::set_x_range(double min, double max) {
  check_range(min, max, "Figure::set_x_range");
  has_x_range_ = true;
  x_min_ = min;
  x_max_ = max;
  return *this;
}

Figure& Figure::set_y_range(double min, double max) {
  check_range(min, max, "Figure::set_y_range");
  has_y_range_ = true;
  y_min_ = min;
  y_max_ = max;
  return *this;
}

Figure& Figure::set_equal_aspect(bool equal) {
  equal_aspect_ = equal;
  return *this;
}

Figure& Figure::set_legend(LegendPosition position) {
  legend_ = position;
  return *this;
}

Figure& Figure::set_grid(bool grid) {
  grid_ = grid;
  return *this;
}

Figure& Figure::set_id_prefix(std::string prefix) {
  if (!is_xml_name(prefix)) {
    throw std::invalid_argument("Figure::set_id_prefix: '" + prefix + "' is not a valid XML name");
  }
  id_prefix_ = std::move(prefix);
  return *this;
}

Figure& Figure::add_line(Series series) {
  if (series.x.size() != series.y.size()) {
    throw std::invalid_argument("Figure::add_line: series '" + series.label + "' has " +
                                std::to_string(series.x.size()) + " x and " +
                                std::to_string(series.y.size()) + " y values");
  }
  if (!(series.width > 0.0) || !std::isfinite(series.width)) {
    throw std::invalid_argument("Figure::add_line: series '" + series.label +
                                "' needs a positive finite width");
  }
  if (series.color.empty()) series.color = std::string(palette_color(auto_colors_++));
  elements_.emplace_back(std::move(series));
  return *this;
}

Figure& Figure::add_band(Band band) {
  if (band.lower.size() != band.x.size() || band.upper.size() != band.x.size()) {
    throw std::invalid_argument("Figure::add_band: band '" + band.label +
                                "' needs x, lower and upper of equal length");
  }
  check_opacity(band.opacity, "Figure::add_band");
  if (band.color.empty()) band.color = std::string(palette_color(auto_colors_++));
  elements_.emplace_back(std::move(band));
  return *this;
}

Figure& Figure::add_polygon(std::vector<Point> vertices, ShapeStyle style) {
  check_opacity(style.opacity, "Figure::add_polygon");
  check_style_number(style.stroke_width, false, "Figure::add_polygon", "stroke_width");
  std::erase_if(vertices, [](const Point& p) { return !finite2(p.x, p.y); });
  elements_.emplace_back(Polygon{std::move(vertices), std::move(style)});
  return *this;
}

Figure& Figure::add_ellipse(double cx, double cy, double semi_major, double semi_minor,
                            double heading, ShapeStyle style) {
  if (!(semi_major >= 0.0) || !(semi_minor >= 0.0) || !std::isfinite(semi_major) ||
      !std::isfinite(semi_minor)) {
    throw std::invalid_argument("Figure::add_ellipse: semi-axes must be finite and >= 0");
  }
  check_opacity(style.opacity, "Figure::add_ellipse");
  if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(heading)) return *this;
  const double c = std::cos(heading);
  const double s = std::sin(heading);
  std::vector<Point> vertices;
  vertices.reserve(kEllipseVertices);
  for (int i = 0; i < kEllipseVertices; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kEllipseVertices;
    const double ex = semi_major * std::cos(a);
    const double ey = semi_minor * std::sin(a);
    vertices.push_back({cx + c * ex - s * ey, cy + s * ex + c * ey});
  }
  return add_polygon(std::move(vertices), std::move(style));
}

Figure& Figure::add_circle(double cx, double cy, double radius, ShapeStyle style) {
  return add_ellipse(cx, cy, radius, radius, 0.0, std::move(style));
}

Figure& Figure::add_vertical_line(double x, std::string label, RuleStyle style) {
  check_style_number(style.width, true, "Figure::add_vertical_line", "width");
  if (std::isfinite(x)) elements_.emplace_back(Rule{true, x, std::move(label), std::move(style)});
  return *this;
}

Figure& Figure::add_horizontal_line(double y, std::string label, RuleStyle style) {
  check_style_number(style.width, true, "Figure::add_horizontal_line", "width");
  if (std::isfinite(y)) elements_.emplace_back(Rule{false, y, std::move(label), std::move(style)});
  return *this;
}

Figure& Figure::add_text(double x, double y, std::string text, TextStyle style) {
  check_style_number(style.size_px, true, "Figure::add_text", "size_px");
  if (!finite2(style.dx_px, style.dy_px)) {
    throw std::invalid_argument("Figure::add_text: dx_px and dy_px must be finite");
  }
  if (finite2(x, y)) elements_.emplace_back(Text{{x, y}, std::move(text), std::move(style)});
  return *this;
}

bool Figure::empty() const {
  for (const Element& e : elements_) {
    if (const auto* s = std::get_if<Series>(&e)) {
      for (std::size_t i = 0; i < s->x.size(); ++i) {
        if (finite2(s->x[i], s->y[i])) return false;
      }
    } else if (const auto* b = std::get_if<Band>(&e)) {
      for (std::size_t i = 0; i < b->x.size(); ++i) {
        if (finite2(b->x[i], b->lower[i]) && std::isfinite(b->upper[i])) return false;
      }
    } else if (const auto* p = std::get_if<Polygon>(&e)) {
      if (p->vertices.size() >= 3) return false;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
// Layout

PlotLayout Figure::layout(int width_px, int height_px) const {
  if (width_px < kMinWidthPx || height_px < kMinHeightPx) {
    throw std::invalid_argument("Figure: figure size " + std::to_string(width_px) + " x " +
                                std::to_string(height_px) + " px is below 160 x 120 px");
  }
  Extent ex;
  Extent ey;
  for (const Element& e : elements_) {
    if (const auto* s = std::get_if<Series>(&e)) {
      for (std::size_t i = 0; i < s->x.size(); ++i) {
        if (!finite2(s->x[i], s->y[i])) continue;
        ex.add(s->x[i]);
        ey.add(s->y[i]);
      }
    } else if (const auto* b = std::get_if<Band>(&e)) {
      for (std::size_t i = 0; i < b->x.size(); ++i) {
        if (!finite2(b->x[i], b->lower[i]) || !std::isfinite(b->upper[i])) continue;
        ex.add(b->x[i]);
        ey.add(b->lower[i]);
        ey.add(b->upper[i]);
      }
    } else if (const auto* p = std::get_if<Polygon>(&e)) {
      if (p->vertices.size() < 3) continue;
      for (const Point& v : p->vertices) {
        ex.add(v.x);
        ey.add(v.y);
      }
    } else if (const auto* r = std::get_if<Rule>(&e)) {
      (r->vertical ? ex : ey).add(r->value);
    }
  }

  PlotLayout out;
  out.width_px = width_px;
  out.height_px = height_px;
  const double top = title_.empty() ? 14.0 : 34.0;
  const double right = 18.0;
  const double tick_band = kTickLengthPx + 4.0 + kFontPx + 4.0;  // tick, gap, label, gap
  const double bottom = tick_band + (x_label_.empty() ? 6.0 : 20.0);
  const double w = width_px;
  const double h = height_px;

  auto base_axis = [&](bool fixed, double lo, double hi, const Extent& e, int target) {
    if (fixed) return axis_within(lo, hi, target);
    if (!e.valid) return nice_axis(0.0, 1.0, target);
    if (equal_aspect_ && usable_span(e.min, e.max)) {
      // Maps: a tight fit, since widening to nice bounds wastes the frame.
      const double pad = kMapMargin * (e.max - e.min);
      return axis_within(e.min - pad, e.max + pad, target);
    }
    return nice_axis(e.min, e.max, target);
  };

  auto compute = [&](double left) {
    out.plot_left_px = left;
    out.plot_top_px = top;
    out.plot_width_px = std::max(20.0, w - left - right);
    out.plot_height_px = std::max(20.0, h - top - bottom);
    const double pw = out.plot_width_px;
    const double ph = out.plot_height_px;
    const int y_target = std::clamp(static_cast<int>(ph / 50.0), 3, 8);
    for (int x_target = std::clamp(static_cast<int>(pw / 80.0), 3, 10); x_target >= 2; --x_target) {
      out.x = base_axis(has_x_range_, x_min_, x_max_, ex, x_target);
      out.y = base_axis(has_y_range_, y_min_, y_max_, ey, y_target);
      if (equal_aspect_) {
        const long double sx = pw / (static_cast<long double>(out.x.max) - out.x.min);
        const long double sy = ph / (static_cast<long double>(out.y.max) - out.y.min);
        if (sx > sy) {
          const long double c = 0.5L * (static_cast<long double>(out.x.min) + out.x.max);
          const long double half = 0.5L * pw / sy;
          out.x =
              axis_within(static_cast<double>(c - half), static_cast<double>(c + half), x_target);
        } else if (sy > sx) {
          const long double c = 0.5L * (static_cast<long double>(out.y.min) + out.y.max);
          const long double half = 0.5L * ph / sx;
          out.y =
              axis_within(static_cast<double>(c - half), static_cast<double>(c + half), y_target);
        }
      }
      // Stop once neighbouring x tick labels do not overlap.
      double widest = 0.0;
      for (const std::string& l : out.x.labels)
        widest = std::max(widest, text_width_px(l, kFontPx));
      if (widest + 8.0 <= out.x.step * out.x_scale()) break;
    }
  };
  auto left_for_labels = [&] {
    double widest = 0.0;
    for (const std::string& l : out.y.labels) widest = std::max(widest, text_width_px(l, kFontPx));
    return std::ceil(8.0 + (y_label_.empty() ? 0.0 : 18.0) + widest + kTickLengthPx + 4.0);
  };

  // The left margin fits the y tick labels, which depend on the range, which
  // (with equal aspect) depends on the margin: fit once, then only grow.
  double left = 48.0;
  compute(left);
  left = left_for_labels();
  compute(left);
  for (int pass = 0; pass < 3; ++pass) {
    const double needed = left_for_labels();
    if (needed <= left) break;
    left = needed;
    compute(left);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Rendering

std::string Figure::to_svg(int width_px, int height_px) const {
  const PlotLayout L = layout(width_px, height_px);
  const double left = L.plot_left_px;
  const double top = L.plot_top_px;
  const double right = left + L.plot_width_px;
  const double bottom = top + L.plot_height_px;
  const long double x_span = static_cast<long double>(L.x.max) - L.x.min;
  const long double y_span = static_cast<long double>(L.y.max) - L.y.min;

  auto to_uv = [&](double x, double y) {
    return UV{(static_cast<long double>(x) - L.x.min) / x_span,
              (static_cast<long double>(y) - L.y.min) / y_span};
  };
  auto px_x = [&](long double u) {
    return static_cast<double>(left + u * static_cast<long double>(L.plot_width_px));
  };
  auto px_y = [&](long double v) {
    return static_cast<double>(bottom - v * static_cast<long double>(L.plot_height_px));
  };
  auto points_attr = [&](const std::vector<UV>& pts) {
    std::string s = " points=\"";
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i > 0) s += ' ';
      s += px(px_x(pts[i].u)) + "," + px(px_y(pts[i].v));
    }
    return s + "\"";
  };
  auto shape_paint = [&](const ShapeStyle& st) {
    const std::string fill = st.fill.empty() ? "none" : st.fill;
    const std::string stroke = st.stroke.empty() ? "none" : st.stroke;
    std::string s = attr("fill", fill);
    if (fill != "none" && st.opacity < 1.0) s += attr("fill-opacity", num(st.opacity));
    s += attr("stroke", stroke);
    if (stroke != "none") {
      s += attr("stroke-width", num(st.stroke_width));
      if (st.dashed) s += attr("stroke-dasharray", dash_array(st.stroke_width));
    }
    return s;
  };

  std::string svg;
  svg.reserve(16384);
  svg += "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n";
  svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
         std::to_string(width_px) + "\" height=\"" + std::to_string(height_px) +
         "\" viewBox=\"0 0 " + std::to_string(width_px) + " " + std::to_string(height_px) + "\"" +
         attr("font-family", kFontFamily) + " font-size=\"" + num(kFontPx) + "\">\n";
  if (!title_.empty()) svg += "<title>" + xml_escape(title_) + "</title>\n";
  const std::string clip_id = id_prefix_ + "-clip";
  svg += "<defs><clipPath id=\"" + clip_id + "\"><rect x=\"" + px(left) + "\" y=\"" + px(top) +
         "\" width=\"" + px(L.plot_width_px) + "\" height=\"" + px(L.plot_height_px) +
         "\"/></clipPath></defs>\n";
  svg += "<rect class=\"background\" x=\"0\" y=\"0\" width=\"" + std::to_string(width_px) +
         "\" height=\"" + std::to_string(height_px) + "\" fill=\"#ffffff\"/>\n";

  // Grid.
  if (grid_) {
    svg += "<g class=\"grid\" stroke=\"#e5e5e5\" stroke-width=\"1\">\n";
    for (double t : L.x.ticks) {
      const std::string x = px(L.to_px_x(t));
      svg += "<line x1=\"" + x + "\" y1=\"" + px(top) + "\" x2=\"" + x + "\" y2=\"" + px(bottom) +
             "\"/>\n";
    }
    for (double t : L.y.ticks) {
      const std::string y = px(L.to_px_y(t));
      svg += "<line x1=\"" + px(left) + "\" y1=\"" + y + "\" x2=\"" + px(right) + "\" y2=\"" + y +
             "\"/>\n";
    }
    svg += "</g>\n";
  }

  // Data, clipped to the axes.
  std::string overlay;  // rule labels, drawn unclipped above the frame
  svg += "<g class=\"data\" clip-path=\"url(#" + clip_id + ")\">\n";
  for (const Element& element : elements_) {
    if (const auto* s = std::get_if<Series>(&element)) {
      svg += "<g class=\"series\">";
      if (!s->label.empty()) svg += "<title>" + xml_escape(s->label) + "</title>";
      svg += "\n";
      const std::string stroke = attr("stroke", s->color) + " stroke-width=\"" + num(s->width) +
                                 "\"" +
                                 (s->dashed ? attr("stroke-dasharray", dash_array(s->width)) : "");
      std::vector<std::vector<UV>> runs(1);
      std::vector<UV> marks;
      for (std::size_t i = 0; i < s->x.size(); ++i) {
        if (!finite2(s->x[i], s->y[i])) {
          if (!runs.back().empty()) runs.emplace_back();
          continue;
        }
        runs.back().push_back(to_uv(s->x[i], s->y[i]));
        if (s->markers && in_guard(runs.back().back())) marks.push_back(runs.back().back());
      }
      for (const std::vector<UV>& run : runs) {
        for (const std::vector<UV>& piece : clip_polyline(run)) {
          if (piece.empty()) continue;
          if (piece.size() == 1) {
            svg += "<circle cx=\"" + px(px_x(piece[0].u)) + "\" cy=\"" + px(px_y(piece[0].v)) +
                   "\" r=\"" + num(s->width) + "\"" + attr("fill", s->color) + "/>\n";
          } else {
            svg += "<polyline fill=\"none\"" + stroke +
                   " stroke-linejoin=\"round\" stroke-linecap=\"round\"" + points_attr(piece) +
                   "/>\n";
          }
        }
      }
      if (!marks.empty()) {
        svg += "<g class=\"markers\"" + attr("fill", s->color) + ">\n";
        const std::string r = num(std::max(2.0, 1.6 * s->width));
        for (const UV& m : marks) {
          svg += "<circle cx=\"" + px(px_x(m.u)) + "\" cy=\"" + px(px_y(m.v)) + "\" r=\"" + r +
                 "\"/>\n";
        }
        svg += "</g>\n";
      }
      svg += "</g>\n";
    } else if (const auto* b = std::get_if<Band>(&element)) {
      std::vector<std::pair<std::vector<UV>, std::vector<UV>>> runs(1);
      for (std::size_t i = 0; i < b->x.size(); ++i) {
        if (!finite2(b->x[i], b->lower[i]) || !std::isfinite(b->upper[i])) {
          if (!runs.back().first.empty()) runs.emplace_back();
          continue;
        }
        runs.back().first.push_back(to_uv(b->x[i], b->upper[i]));
        runs.back().second.push_back(to_uv(b->x[i], b->lower[i]));
      }
      svg += "<g class=\"band\">";
      if (!b->label.empty()) svg += "<title>" + xml_escape(b->label) + "</title>";
      svg += "\n";
      for (auto& [upper, lower] : runs) {
        if (upper.size() < 2) continue;
        std::vector<UV> poly = std::move(upper);
        poly.insert(poly.end(), lower.rbegin(), lower.rend());
        poly = clip_polygon(std::move(poly));
        if (poly.size() < 3) continue;
        svg += "<polygon" + attr("fill", b->color) + " fill-opacity=\"" + num(b->opacity) +
               "\" stroke=\"none\"" + points_attr(poly) + "/>\n";
      }
      svg += "</g>\n";
    } else if (const auto* p = std::get_if<Polygon>(&element)) {
      if (p->vertices.size() < 3) continue;
      std::vector<UV> poly;
      poly.reserve(p->vertices.size());
      for (const Point& v : p->vertices) poly.push_back(to_uv(v.x, v.y));
      poly = clip_polygon(std::move(poly));
      if (poly.size() < 3) continue;
      svg += "<polygon" + shape_paint(p->style) + " stroke-linejoin=\"round\"" + points_attr(poly) +
             "/>\n";
    } else if (const auto* r = std::get_if<Rule>(&element)) {
      const UV at = r->vertical ? to_uv(r->value, L.y.min) : to_uv(L.x.min, r->value);
      const long double pos = r->vertical ? at.u : at.v;
      if (pos < -1e-9L || pos > 1.0L + 1e-9L) continue;
      const std::string style =
          attr("stroke", r->style.color) + " stroke-width=\"" + num(r->style.width) + "\"" +
          (r->style.dashed ? attr("stroke-dasharray", dash_array(r->style.width)) : "");
      const std::string label_style = attr("fill", r->style.color);
      if (r->vertical) {
        const double x = px_x(pos);
        svg += "<line class=\"rule\" x1=\"" + px(x) + "\" y1=\"" + px(top) + "\" x2=\"" + px(x) +
               "\" y2=\"" + px(bottom) + "\"" + style + "/>\n";
        if (!r->label.empty()) {
          const bool flip = x + 4.0 + text_width_px(r->label, kFontPx) > right;
          overlay += text_element(flip ? x - 4.0 : x + 4.0, top + kFontPx + 3.0, r->label,
                                  flip ? "end" : "start", label_style);
        }
      } else {
        const double y = px_y(pos);
        svg += "<line class=\"rule\" x1=\"" + px(left) + "\" y1=\"" + px(y) + "\" x2=\"" +
               px(right) + "\" y2=\"" + px(y) + "\"" + style + "/>\n";
        if (!r->label.empty()) {
          const bool below = y - 4.0 - kFontPx < top;
          overlay += text_element(right - 4.0, below ? y + kFontPx + 2.0 : y - 4.0, r->label, "end",
                                  label_style);
        }
      }
    }
  }
  svg += "</g>\n";

  // Frame, ticks and tick labels.
  svg += "<rect class=\"frame\" x=\"" + px(left) + "\" y=\"" + px(top) + "\" width=\"" +
         px(L.plot_width_px) + "\" height=\"" + px(L.plot_height_px) +
         "\" fill=\"none\" stroke=\"#333333\" stroke-width=\"1\"/>\n";
  svg += "<g class=\"ticks\" stroke=\"#333333\" stroke-width=\"1\">\n";
  for (double t : L.x.ticks) {
    const std::string x = px(L.to_px_x(t));
    svg += "<line x1=\"" + x + "\" y1=\"" + px(bottom) + "\" x2=\"" + x + "\" y2=\"" +
           px(bottom + kTickLengthPx) + "\"/>\n";
  }
  for (double t : L.y.ticks) {
    const std::string y = px(L.to_px_y(t));
    svg += "<line x1=\"" + px(left - kTickLengthPx) + "\" y1=\"" + y + "\" x2=\"" + px(left) +
           "\" y2=\"" + y + "\"/>\n";
  }
  svg += "</g>\n<g class=\"tick-labels\" fill=\"#333333\">\n";
  for (std::size_t i = 0; i < L.x.ticks.size(); ++i) {
    svg += text_element(L.to_px_x(L.x.ticks[i]), bottom + kTickLengthPx + 3.0 + kFontPx,
                        L.x.labels[i], "middle");
  }
  for (std::size_t i = 0; i < L.y.ticks.size(); ++i) {
    svg += text_element(left - kTickLengthPx - 3.0, L.to_px_y(L.y.ticks[i]), L.y.labels[i], "end",
                        " dy=\"0.35em\"");
  }
  svg += "</g>\n";

  // Axis labels and title.
  if (!x_label_.empty()) {
    svg += text_element(left + 0.5 * L.plot_width_px, height_px - 8.0, x_label_, "middle",
                        " class=\"axis-label\" fill=\"#222222\"");
  }
  if (!y_label_.empty()) {
    const double cx = 8.0 + kFontPx;
    const double cy = top + 0.5 * L.plot_height_px;
    svg += "<text class=\"axis-label\" transform=\"translate(" + px(cx) + "," + px(cy) +
           ") rotate(-90)\" x=\"0\" y=\"0\" text-anchor=\"middle\" fill=\"#222222\">" +
           xml_escape(y_label_) + "</text>\n";
  }
  if (!title_.empty()) {
    svg += text_element(0.5 * width_px, 22.0, title_, "middle",
                        " class=\"title\" font-size=\"14\" font-weight=\"bold\" fill=\"#111111\"");
  }

  // Reference line labels, annotations and the "no data" note.
  svg += "<g class=\"annotations\">\n" + overlay;
  for (const Element& element : elements_) {
    const auto* t = std::get_if<Text>(&element);
    if (t == nullptr) continue;
    const UV at = to_uv(t->at.x, t->at.y);
    if (at.u < -1e-9L || at.u > 1.0L + 1e-9L || at.v < -1e-9L || at.v > 1.0L + 1e-9L) continue;
    svg +=
        text_element(px_x(at.u) + t->style.dx_px, px_y(at.v) + t->style.dy_px, t->text,
                     anchor_name(t->style.anchor),
                     attr("fill", t->style.color) + " font-size=\"" + num(t->style.size_px) + "\"");
  }
  if (empty()) {
    svg += text_element(left + 0.5 * L.plot_width_px, top + 0.5 * L.plot_height_px, "no data",
                        "middle", " class=\"no-data\" fill=\"#888888\" font-style=\"italic\"");
  }
  svg += "</g>\n";

  // Legend.
  struct Entry {
    std::string label;
    bool line = true;
    std::string color;
    double width = 1.5;
    bool dashed = false;
    bool markers = false;
    std::string fill;
    std::string stroke;
    double opacity = 1.0;
  };
  std::vector<Entry> entries;
  for (const Element& element : elements_) {
    if (const auto* s = std::get_if<Series>(&element); s && !s->label.empty()) {
      entries.push_back({s->label, true, s->color, s->width, s->dashed, s->markers, {}, {}, 1.0});
    } else if (const auto* b = std::get_if<Band>(&element); b && !b->label.empty()) {
      entries.push_back({b->label, false, {}, 1.0, false, false, b->color, "none", b->opacity});
    } else if (const auto* p = std::get_if<Polygon>(&element); p && !p->style.label.empty()) {
      entries.push_back({p->style.label,
                         false,
                         {},
                         p->style.stroke_width,
                         p->style.dashed,
                         false,
                         paint(p->style.fill),
                         paint(p->style.stroke),
                         p->style.opacity});
    }
  }
  if (legend_ != LegendPosition::kNone && !entries.empty()) {
    constexpr double kRow = 16.0;
    constexpr double kSwatch = 24.0;
    constexpr double kPad = 6.0;
    double widest = 0.0;
    for (const Entry& e : entries) widest = std::max(widest, text_width_px(e.label, kFontPx));
    const double box_w = kPad + kSwatch + kPad + widest + kPad;
    const double box_h = kPad + kRow * static_cast<double>(entries.size());
    const bool at_right =
        legend_ == LegendPosition::kTopRight || legend_ == LegendPosition::kBottomRight;
    const bool at_top = legend_ == LegendPosition::kTopRight || legend_ == LegendPosition::kTopLeft;
    const double bx = at_right ? right - 8.0 - box_w : left + 8.0;
    const double by = at_top ? top + 8.0 : bottom - 8.0 - box_h;
    svg += "<g class=\"legend\">\n<rect x=\"" + px(bx) + "\" y=\"" + px(by) + "\" width=\"" +
           px(box_w) + "\" height=\"" + px(box_h) +
           "\" fill=\"#ffffff\" fill-opacity=\"0.85\" stroke=\"#cccccc\" stroke-width=\"1\"/>\n";
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const Entry& e = entries[i];
      const double cy = by + kPad + kRow * (static_cast<double>(i) + 0.5) - 1.0;
      const double sx = bx + kPad;
      if (e.line) {
        svg += "<line x1=\"" + px(sx) + "\" y1=\"" + px(cy) + "\" x2=\"" + px(sx + kSwatch) +
               "\" y2=\"" + px(cy) + "\"" + attr("stroke", e.color) + " stroke-width=\"" +
               num(e.width) + "\"" +
               (e.dashed ? attr("stroke-dasharray", dash_array(e.width)) : "") + "/>\n";
        if (e.markers) {
          svg += "<circle cx=\"" + px(sx + 0.5 * kSwatch) + "\" cy=\"" + px(cy) + "\" r=\"" +
                 num(std::max(2.0, 1.6 * e.width)) + "\"" + attr("fill", e.color) + "/>\n";
        }
      } else {
        ShapeStyle st;
        st.fill = e.fill;
        st.stroke = e.stroke;
        st.opacity = e.opacity;
        st.stroke_width = e.width;
        st.dashed = e.dashed;
        svg += "<rect x=\"" + px(sx) + "\" y=\"" + px(cy - 5.0) + "\" width=\"" + px(kSwatch) +
               "\" height=\"10\"" + shape_paint(st) + "/>\n";
      }
      svg += text_element(sx + kSwatch + kPad, cy, e.label, "start",
                          " dy=\"0.35em\" fill=\"#222222\"");
    }
    svg += "</g>\n";
  }
  svg += "</svg>\n";
  return svg;
}

// ---------------------------------------------------------------------------
// Files

void write_svg_atomically(const std::string& path, const std::string& svg) {
  write_file_atomically(path, svg);
}

// ---------------------------------------------------------------------------
// Tables

namespace {

std::string_view trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool is_number(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t int_digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++int_digits;
  std::size_t frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++frac_digits;
  }
  if (int_digits + frac_digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

bool is_numeric_cell(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.back() == '%') s = trim(s.substr(0, s.size() - 1));
  for (std::string_view pm : {std::string_view("\xC2\xB1"), std::string_view("+/-")}) {
    const std::size_t at = s.find(pm);
    if (at != std::string_view::npos && at > 0) {
      return is_number(trim(s.substr(0, at))) && is_number(trim(s.substr(at + pm.size())));
    }
  }
  return is_number(s);
}

bool is_neutral_cell(std::string_view s) {
  s = trim(s);
  return s.empty() || s == "-" || s == "\xE2\x80\x94" || s == "\xE2\x80\x93" || s == "n/a" ||
         s == "N/A";
}

std::string table_cell(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '|') {
      out += "\\|";
    } else if (c == '\r' || c == '\n') {
      if (c == '\r' && i + 1 < s.size() && s[i + 1] == '\n') ++i;
      out += ' ';
    } else {
      out += c;
    }
  }
  return std::string(trim(out));
}

}  // namespace

Table::Table(std::vector<std::string> header) : header_(std::move(header)) {
  if (header_.empty()) throw std::invalid_argument("Table: the header needs at least one column");
  align_.assign(header_.size(), Align::kAuto);
}

Table& Table::set_align(std::size_t column, Align align) {
  if (column >= columns()) {
    throw std::out_of_range("Table::set_align: column " + std::to_string(column) + " of " +
                            std::to_string(columns()));
  }
  align_[column] = align;
  return *this;
}

Table& Table::add_row(std::vector<std::string> cells) {
  if (cells.size() != columns()) {
    throw std::invalid_argument("Table::add_row: " + std::to_string(cells.size()) + " cells for " +
                                std::to_string(columns()) + " columns");
  }
  rows_.push_back(std::move(cells));
  return *this;
}

std::string Table::to_markdown() const {
  const std::size_t n = columns();
  std::vector<std::vector<std::string>> cells;
  cells.reserve(rows_.size() + 1);
  cells.emplace_back();
  for (const std::string& h : header_) cells.back().push_back(table_cell(h));
  for (const auto& row : rows_) {
    cells.emplace_back();
    for (const std::string& c : row) cells.back().push_back(table_cell(c));
  }

  std::vector<Align> align(align_);
  std::vector<std::size_t> width(n, 3);
  for (std::size_t c = 0; c < n; ++c) {
    bool any_number = false;
    bool all_numeric = true;
    for (std::size_t r = 0; r < cells.size(); ++r) {
      width[c] = std::max(width[c], code_points(cells[r][c]));
      if (r == 0 || is_neutral_cell(cells[r][c])) continue;
      const bool numeric = is_numeric_cell(cells[r][c]);
      any_number = any_number || numeric;
      all_numeric = all_numeric && numeric;
    }
    if (align[c] == Align::kAuto)
      align[c] = any_number && all_numeric ? Align::kRight : Align::kLeft;
  }

  auto pad = [&](const std::string& s, std::size_t c) {
    const std::size_t extra = width[c] - code_points(s);
    std::size_t before = 0;
    if (align[c] == Align::kRight) before = extra;
    if (align[c] == Align::kCenter) before = extra / 2;
    std::string out(before, ' ');
    out += s;
    out.append(extra - before, ' ');
    return out;
  };
  auto line = [&](const std::vector<std::string>& row) {
    std::string s = "|";
    for (std::size_t c = 0; c < n; ++c) {
      s += ' ';
      s += pad(row[c], c);
      s += " |";
    }
    return s + "\n";
  };

  std::string out = line(cells[0]);
  out += "|";
  for (std::size_t c = 0; c < n; ++c) {
    switch (align[c]) {
      case Align::kRight:
        out += ' ';
        out.append(width[c] - 1, '-');
        out += ": |";
        break;
      case Align::kCenter:
        out += " :";
        out.append(width[c] - 2, '-');
        out += ": |";
        break;
      default:
        out += " :";
        out.append(width[c] - 1, '-');
        out += " |";
    }
  }
  out += "\n";
  for (std::size_t r = 1; r < cells.size(); ++r) out += line(cells[r]);
  return out;
}

}  // namespace dtmpc::plot
