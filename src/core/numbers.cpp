#include "core/numbers.hpp"

#include <fast_float/fast_float.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace attitude {

namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t'))
        s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t'))
        s.remove_suffix(1);
    return s;
}

// Whether the mantissa of a decimal that parsed (the text before any
// exponent) has a digit other than 0: such a text read as zero underflowed.
bool has_nonzero_digit(std::string_view number) {
    for (char c : number) {
        if (c == 'e' || c == 'E') break;
        if (c >= '1' && c <= '9') return true;
    }
    return false;
}

// A decimal as the digits of its significand and a power of ten:
// value = digits[0].digits[1..] x 10^exponent.
struct Decimal {
    bool negative = false;
    std::string digits;
    int exponent = 0;
};

// "%.*e" output ("-1.2500e+03") as a Decimal, trailing zeros dropped.
Decimal decimal_of(const char* scientific) {
    Decimal d;
    const char* p = scientific;
    if (*p == '-') d.negative = true, ++p;
    for (; *p && *p != 'e'; ++p)
        if (*p != '.') d.digits += *p;
    if (*p == 'e') d.exponent = std::atoi(p + 1);
    while (d.digits.size() > 1 && d.digits.back() == '0')
        d.digits.pop_back();
    return d;
}

std::string plain_text(const Decimal& d) {
    std::string s = d.negative ? "-" : "";
    const int n = static_cast<int>(d.digits.size());
    if (d.exponent < 0)
        return s + "0." + std::string(static_cast<size_t>(-d.exponent - 1), '0') + d.digits;
    if (n - 1 <= d.exponent)
        return s + d.digits + std::string(static_cast<size_t>(d.exponent - (n - 1)), '0');
    return s + d.digits.substr(0, static_cast<size_t>(d.exponent) + 1) + "." +
           d.digits.substr(static_cast<size_t>(d.exponent) + 1);
}

// As printf's %e writes it: at least two digits of exponent ("1e+13", "1.5e-05").
std::string exponent_text(const Decimal& d) {
    char power[16];
    std::snprintf(power, sizeof power, "e%c%02d", d.exponent < 0 ? '-' : '+', std::abs(d.exponent));
    std::string s = d.negative ? "-" : "";
    s += d.digits.substr(0, 1);
    if (d.digits.size() > 1) s += "." + d.digits.substr(1);
    return s + power;
}

std::string laid_out(const Decimal& d, double value, NumberLayout layout) {
    const double magnitude = std::fabs(value);
    if (magnitude == 0) return d.negative ? "-0" : "0";
    if (layout == NumberLayout::Plain)
        return magnitude >= 1e-4 && magnitude < 1e15 ? plain_text(d) : exponent_text(d);
    if (magnitude < 1e6 && value == std::floor(value)) return plain_text(d);
    std::string plain = plain_text(d), exponent = exponent_text(d);
    return plain.size() <= exponent.size() ? plain : exponent;
}

std::string not_finite(double value) {
    if (std::isnan(value)) return "nan";
    return value < 0 ? "-inf" : "inf";
}

}  // namespace

std::string angle_degrees_problem(double degrees) {
    if (std::fabs(degrees) <= kMaxAngleDegrees) return "";
    return shortest(degrees) + " degrees is out of range (at most 1e9 in magnitude)";
}

Result<double> parse_number(std::string_view text) {
    std::string_view s = trim(text);
    const std::string quoted = "'" + std::string(text) + "'";
    if (s.empty()) return error("empty number");
    if (s.front() == '+') {
        s.remove_prefix(1);
        if (!s.empty() && (s.front() == '-' || s.front() == '+'))
            return error(quoted + " is not a number");
    }
    double value = 0;
    const auto [end, ec] = fast_float::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size()) return error(quoted + " is not a number");
    // fast_float reads "inf" and "nan" as the standard's from_chars does,
    // and an overflow as infinity, an underflow as zero, where the standard
    // reports them out of range.
    const bool spelt_in_letters = s.find_first_of("iInN") != std::string_view::npos;
    if (!std::isfinite(value))
        return error(quoted + (spelt_in_letters ? " is not a finite number" : " is out of range"));
    if (value == 0 && has_nonzero_digit(s)) return error(quoted + " is out of range");
    return value;
}

Result<std::vector<double>> parse_number_list(std::string_view text, size_t count) {
    std::vector<double> values;
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        const std::string_view part = text.substr(
            start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
        auto number = parse_number(part);
        if (!number) {
            const std::string which = "number " + std::to_string(values.size() + 1);
            return error(which + ": " + number.error().message);
        }
        values.push_back(*number);
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    if (count != 0 && values.size() != count)
        return error("expected " + std::to_string(count) + " comma-separated numbers, got " +
                     std::to_string(values.size()));
    return values;
}

namespace {
// The first p in 1..17 whose p-digit rounding of `value` the text test
// accepts, laid out; empty when none does. The correctly rounded p-digit
// decimal is the nearest one of p digits, so the first p that reads back is
// the fewest digits.
template <class ReadsBack>
std::string fewest_digits(double value, NumberLayout layout, const ReadsBack& reads_back) {
    char buf[40];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*e", precision - 1, value);
        if (reads_back(buf)) return laid_out(decimal_of(buf), value, layout);
    }
    return "";
}
}  // namespace

std::string shortest_where(double value, NumberLayout layout,
                           const std::function<bool(double)>& reads_back) {
    if (!std::isfinite(value)) return reads_back(value) ? not_finite(value) : "";
    return fewest_digits(value, layout,
                         [&](const char* text) { return reads_back(std::strtod(text, nullptr)); });
}

std::string shortest(double value, NumberLayout layout) {
    if (!std::isfinite(value)) return not_finite(value);
    // 17 significant digits always read back (IEEE 754 binary64).
    return fewest_digits(value, layout,
                         [value](const char* text) { return std::strtod(text, nullptr) == value; });
}

std::string shortest(float value, NumberLayout layout) {
    const auto widened = static_cast<double>(value);  // exact: every float is a double
    if (!std::isfinite(value)) return not_finite(widened);
    // Read as a float directly: through a double, a text can round twice.
    return fewest_digits(widened, layout,
                         [value](const char* text) { return std::strtof(text, nullptr) == value; });
}

}  // namespace attitude
