#pragma once
// Text of dtmpc's figures and tables: numbers printed the same on every
// machine (independent of the C locale, '.' as the decimal point) and text
// escaped for XML.

#include <string>
#include <string_view>

namespace dtmpc::plot {

/// `value` rounded to `significant` significant digits (clamped to [1, 17]) and
/// printed in the shortest plain form: trailing zeros and a trailing '.' are
/// removed, a result that rounds to zero prints "0" (never "-0"), so
/// format_number(0.1 + 0.2, 6) == "0.3". Fixed notation is used while the
/// rounded decimal exponent is in [-4, 5] (0.0001 .. 999999), otherwise a
/// compact scientific form without '+' or leading exponent zeros ("1.5e-7",
/// "2e9"). Non-finite values print "nan", "inf", "-inf".
std::string format_number(double value, int significant);

/// `value` with exactly `decimals` digits after the point (clamped to
/// [0, 17]; 0 prints no point), "-0.00" normalised to "0.00". Non-finite
/// values print "nan", "inf", "-inf". For table cells and tick labels.
std::string format_fixed(double value, int decimals);

/// `text` escaped for XML character data and attribute values: & < > " ' become
/// entities; C0 control characters other than tab, newline and carriage return
/// (not allowed in XML 1.0) and bytes that are not valid UTF-8 become U+FFFD.
std::string xml_escape(std::string_view text);

}  // namespace dtmpc::plot
