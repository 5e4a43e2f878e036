#include "core/numbers.hpp"

#include <charconv>
#include <cmath>
#include <string>

namespace attitude {

namespace {
std::string_view trim(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}
}  // namespace

Result<double> parse_number(std::string_view text) {
    std::string_view s = trim(text);
    const std::string quoted = "'" + std::string(text) + "'";
    if (s.empty()) return error("empty number");
    if (s.front() == '+') s.remove_prefix(1);
    double value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec == std::errc::result_out_of_range) return error(quoted + " is out of range");
    if (ec != std::errc() || end != s.data() + s.size()) return error(quoted + " is not a number");
    if (!std::isfinite(value)) return error(quoted + " is not a finite number");
    return value;
}

Result<std::vector<double>> parse_number_list(std::string_view text, size_t count) {
    std::vector<double> values;
    size_t start = 0;
    while (true) {
        const size_t comma = text.find(',', start);
        const std::string_view part =
            text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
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

}  // namespace attitude
