// The one number grammar and the one number layout (core/numbers.hpp),
// checked against the standard library's own shortest round trip and
// parser (libstdc++'s std::to_chars and std::from_chars), which the browser
// build cannot use and the desktop build therefore no longer does.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include "core/numbers.hpp"

namespace attitude {
namespace {

// The layout scenario messages had before: std::to_chars' shortest, whole
// numbers below a million written out. In its plain form a whole number past
// 2^53 has all its exact digits ("922611650061425704960") where shortest()
// writes zeros after the digits that count ("922611650061425700000"): as
// short, and the same double.
std::string to_chars_compact(double v) {
    char buf[64];
    if (v == std::floor(v) && std::fabs(v) < 1e6) {
        const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<long long>(v));
        return v == 0 && std::signbit(v) ? "-0" : std::string(buf, r.ptr);
    }
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

// The standard library's shortest digits, in its scientific form.
template <class T>
std::string to_chars_scientific(T v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
    return std::string(buf, r.ptr);
}

// Significant digits of a decimal text, leading and trailing zeros aside.
size_t significant_digits(const std::string& text) {
    std::string digits;
    for (char c : text) {
        if (c == 'e') break;
        if (c >= '0' && c <= '9') digits += c;
    }
    const size_t first = digits.find_first_not_of('0');
    if (first == std::string::npos) return 1;
    const size_t last = digits.find_last_not_of('0');
    return last - first + 1;
}

double random_double(std::mt19937_64& rng) {
    while (true) {
        const std::uint64_t bits = rng();
        double v;
        std::memcpy(&v, &bits, sizeof v);
        if (std::isfinite(v)) return v;
    }
}

TEST(Shortest, IsTheStandardLibrarysShortestRoundTripForRandomDoubles) {
    std::mt19937_64 rng(20261225);
    for (int i = 0; i < 200000; ++i) {
        // Every bit pattern, and numbers of the sizes people type.
        const double v = i % 2 ? random_double(rng)
                               : std::ldexp(double(rng() % 2000001) - 1e6, int(rng() % 40) - 30);
        const std::string text = shortest(v), oracle = to_chars_compact(v);
        ASSERT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
        ASSERT_EQ(text.size(), oracle.size()) << text << " against " << oracle;
        ASSERT_EQ(text.find('e') == std::string::npos, oracle.find('e') == std::string::npos)
            << text << " against " << oracle;
        ASSERT_EQ(significant_digits(text), significant_digits(to_chars_scientific(v))) << text;
        if (std::fabs(v) < 0x1p53) {
            ASSERT_EQ(text, oracle);
        }
    }
}

TEST(Shortest, CompactLayoutOfTheNumbersMessagesShow) {
    EXPECT_EQ(shortest(100000.0), "100000");
    EXPECT_EQ(shortest(1200.0), "1200");
    EXPECT_EQ(shortest(1e6), "1e+06");
    EXPECT_EQ(shortest(1e12), "1e+12");
    EXPECT_EQ(shortest(1e13), "1e+13");
    EXPECT_EQ(shortest(0.1), "0.1");
    EXPECT_EQ(shortest(1e-5), "1e-05");
    EXPECT_EQ(shortest(0.00012), "0.00012");
    EXPECT_EQ(shortest(-0.0), "-0");
    EXPECT_EQ(shortest(30.0), "30");
    EXPECT_EQ(shortest(29.999999999999996), "29.999999999999996");
    EXPECT_EQ(shortest(-1e-300), "-1e-300");
    EXPECT_EQ(shortest(5e-324), "5e-324");
    EXPECT_EQ(shortest(1.7976931348623157e308), "1.7976931348623157e+308");
    EXPECT_EQ(shortest(std::nan("")), "nan");
    EXPECT_EQ(shortest(-HUGE_VAL), "-inf");
}

TEST(Shortest, PlainLayoutHasNoExponentBetween1eMinus4And1e15) {
    EXPECT_EQ(shortest(90.0, NumberLayout::Plain), "90");
    EXPECT_EQ(shortest(1200.0, NumberLayout::Plain), "1200");
    EXPECT_EQ(shortest(1e13, NumberLayout::Plain), "10000000000000");
    EXPECT_EQ(shortest(0.0001, NumberLayout::Plain), "0.0001");
    EXPECT_EQ(shortest(0.5, NumberLayout::Plain), "0.5");
    EXPECT_EQ(shortest(1e15, NumberLayout::Plain), "1e+15");
    EXPECT_EQ(shortest(1.5e-5, NumberLayout::Plain), "1.5e-05");
    EXPECT_EQ(shortest(0.0, NumberLayout::Plain), "0");
    std::mt19937_64 rng(7);
    for (int i = 0; i < 100000; ++i) {
        const double v = random_double(rng);
        const std::string text = shortest(v, NumberLayout::Plain);
        ASSERT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
        ASSERT_EQ(significant_digits(text), significant_digits(to_chars_scientific(v))) << text;
        const double a = std::fabs(v);
        const bool plain = a >= 1e-4 && a < 1e15;
        ASSERT_EQ(text.find('e') == std::string::npos, plain) << text;
    }
}

TEST(Shortest, FloatsAreWrittenWithTheDigitsOfAFloat) {
    EXPECT_EQ(shortest(0.1f), "0.1");
    EXPECT_EQ(shortest(1.25f), "1.25");
    EXPECT_EQ(shortest(16777217.0f), "16777216");  // 2^24 + 1 is not a float
    std::mt19937 rng(3);
    for (int i = 0; i < 100000; ++i) {
        const std::uint32_t bits = rng();
        float v;
        std::memcpy(&v, &bits, sizeof v);
        if (!std::isfinite(v)) continue;
        const std::string text = shortest(v);
        ASSERT_EQ(std::strtof(text.c_str(), nullptr), v) << text;
        ASSERT_EQ(significant_digits(text), significant_digits(to_chars_scientific(v))) << text;
    }
}

TEST(ParseNumber, AcceptsWhatTheStandardParserAcceptsWithTheSameValue) {
    for (const char* text :
         {"1e-3", "-0", "1E13", "1e+13", ".5", "1.", "00012", "4.9e-324", "1e-320",
          "1.7976931348623157e308", "0.1", "-2.5e-7", "123456789012345678901234567890"}) {
        double expected = 0;
        const auto r = std::from_chars(text, text + std::strlen(text), expected);
        ASSERT_EQ(r.ec, std::errc()) << text;
        const auto got = parse_number(text);
        ASSERT_TRUE(got) << text << ": " << got.error().message;
        EXPECT_EQ(std::memcmp(&*got, &expected, sizeof expected), 0) << text;  // -0 stays -0
    }
    EXPECT_EQ(*parse_number("+2"), 2);
    EXPECT_EQ(*parse_number("  7 "), 7);
}

TEST(ParseNumber, AgreesWithTheStandardParserOnRandomShortestTexts) {
    std::mt19937_64 rng(11);
    for (int i = 0; i < 100000; ++i) {
        const double v = random_double(rng);
        char buf[64];
        const auto w =
            std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, int(rng() % 20));
        const std::string text(buf, w.ptr);
        double expected = 0;
        const auto standard = std::from_chars(text.data(), text.data() + text.size(), expected);
        const auto got = parse_number(text);
        if (standard.ec == std::errc::result_out_of_range) {  // rounded up past the largest double
            ASSERT_FALSE(got) << text;
            ASSERT_EQ(got.error().message, "'" + text + "' is out of range");
            continue;
        }
        ASSERT_TRUE(got) << text;
        ASSERT_EQ(*got, expected) << text;
    }
}

TEST(ParseNumber, RefusesWhatIsNotOneFiniteNumberSayingWhy) {
    EXPECT_EQ(parse_number("1e400").error().message, "'1e400' is out of range");
    EXPECT_EQ(parse_number("-1e400").error().message, "'-1e400' is out of range");
    EXPECT_EQ(parse_number("1e-400").error().message, "'1e-400' is out of range");
    EXPECT_EQ(parse_number("2e-324").error().message, "'2e-324' is out of range");
    EXPECT_EQ(parse_number("inf").error().message, "'inf' is not a finite number");
    EXPECT_EQ(parse_number("-Infinity").error().message, "'-Infinity' is not a finite number");
    EXPECT_EQ(parse_number("nan").error().message, "'nan' is not a finite number");
    EXPECT_EQ(parse_number("").error().message, "empty number");
    for (const char* text : {"1.2.3", "-", "+", "1e", "1e+", "0x10", "1_0", "++1", "+-1", "-+1",
                             "1 2", "e5", ".", "1,5"}) {
        const auto r = parse_number(text);
        ASSERT_FALSE(r) << text << " read as " << *r;
        EXPECT_EQ(r.error().message, "'" + std::string(text) + "' is not a number") << text;
    }
    // Zero spelt with an exponent is zero, not an underflow.
    EXPECT_EQ(*parse_number("0e-400"), 0);
    EXPECT_EQ(*parse_number("0.000e5"), 0);
}

TEST(AngleLimit, OneMessageForEveryReader) {
    EXPECT_EQ(angle_degrees_problem(1e9), "");
    EXPECT_EQ(angle_degrees_problem(-1e9), "");
    EXPECT_EQ(angle_degrees_problem(2e9),
              "2e+09 degrees is out of range (at most 1e9 in magnitude)");
    EXPECT_EQ(angle_degrees_problem(-1000000001),
              "-1000000001 degrees is out of range (at most 1e9 in magnitude)");
}

}  // namespace
}  // namespace attitude
