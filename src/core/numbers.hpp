// The numbers people type and read, in one grammar and one layout for every
// reader and writer of the program: the orientation specs, the command line,
// scenario files, glTF messages and the viewer's number fields.
//
// Portable to the browser build (issue 29): its libc++ has no floating-point
// std::from_chars or std::to_chars, so parsing goes through fast_float
// (libfast-float-dev, header-only) and formatting through snprintf/strtod,
// with the same results as the standard library's shortest round trip.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace attitude {

// Angles beyond this many degrees carry no meaningful fraction of a turn in a
// double and only invite overflow; nobody types them on purpose. The one
// limit of the spec language and the viewer's key forms.
inline constexpr double kMaxAngleDegrees = 1e9;

// "2e+09 degrees is out of range (at most 1e9 in magnitude)" for an angle
// whose magnitude is past kMaxAngleDegrees; empty for one within it. The one
// message of the spec language and the viewer's key forms.
std::string angle_degrees_problem(double degrees);

// One finite number: decimal, with an optional sign, fraction and exponent
// ("1e-3", "-0", "+2", "1E13", ".5"); leading and trailing spaces are
// allowed, nothing else. The message says what is wrong with the text,
// quoting it: "'1.2.3' is not a number", "'1e400' is out of range".
Result<double> parse_number(std::string_view text);

// A comma-separated list of exactly `count` finite numbers (count 0: any
// number of them, at least one).
Result<std::vector<double>> parse_number_list(std::string_view text, size_t count);

// How shortest() lays out the digits it chose.
enum class NumberLayout {
    // Whichever of the plain and the exponent form is shorter (the plain on a
    // tie), as std::to_chars does; whole numbers below a million always
    // plain ("100000", not "1e+05": not what anyone typed).
    Compact,
    // Plain unless the magnitude is below 1e-4 or at least 1e15 (90, not
    // 9e+01; 10000000000000 for 1e13): the orientation specs' layout.
    Plain,
};

// The shortest decimal that reads back as the same double ("0.25",
// "-1e-300", "-0"); "nan", "inf", "-inf" for those.
std::string shortest(double value, NumberLayout layout = NumberLayout::Compact);

// The same for a float: the fewest digits that read back as the same float
// (0.1f is "0.1", not the double's "0.100000001490116").
std::string shortest(float value, NumberLayout layout = NumberLayout::Compact);

// The shortest decimal text near `value` that `reads_back` accepts (given
// the double that text parses to), trying 1 to 17 significant digits;
// empty when none does. shortest() is this with "reads back as the same
// double"; the specs' degrees use "converts to the same radians".
std::string shortest_where(double value, NumberLayout layout,
                           const std::function<bool(double)>& reads_back);

}  // namespace attitude
