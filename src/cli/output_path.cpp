#include "cli/output_path.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <set>

#include "core/ascii.hpp"
#include "core/atomic_file.hpp"

namespace attitude::cli {

namespace {

std::string known_list() {
    std::string s;
    for (const auto& e : output_extensions())
        s += (s.empty() ? "" : ", ") + e;
    return s;
}

// One %d-style conversion: where it starts and ends, its width, zero padding.
struct Conversion {
    std::size_t begin = 0, end = 0;
    int width = 0;
    bool zero = false;
};

// The conversions of `name`, or an error naming what is wrong.
Result<std::vector<Conversion>> conversions(const std::string& name) {
    std::vector<Conversion> found;
    for (std::size_t i = 0; i < name.size(); ++i) {
        if (name[i] != '%') continue;
        if (i + 1 < name.size() && name[i + 1] == '%') {
            ++i;
            continue;
        }
        Conversion c;
        c.begin = i;
        std::size_t j = i + 1;
        if (j < name.size() && name[j] == '0') c.zero = true, ++j;
        while (j < name.size() && std::isdigit(static_cast<unsigned char>(name[j])) &&
               c.width < 100)
            c.width = c.width * 10 + (name[j++] - '0');
        if (j >= name.size() || name[j] != 'd')
            return error("a '%' that is not %d, %Nd, %0Nd or %% (at character " +
                         std::to_string(i + 1) + ")");
        if (c.width > 20) return error("a frame number wider than 20 digits");
        c.end = j + 1;
        found.push_back(c);
        i = j;
    }
    return found;
}

// The name with %% as % (a name with no conversion).
std::string unescaped(const std::string& name) {
    std::string out;
    for (std::size_t i = 0; i < name.size(); ++i) {
        out += name[i];
        if (name[i] == '%' && i + 1 < name.size() && name[i + 1] == '%') ++i;
    }
    return out;
}

}  // namespace

const std::vector<std::string>& output_extensions() {
    static const std::vector<std::string> known = [] {
        std::vector<std::string> all = {".png"};
        for (const auto& e : media::animation_extensions())
            all.push_back(e);
        return all;
    }();
    return known;
}

Result<OutputTarget> parse_output(const std::string& typed) {
    OutputTarget t;
    t.typed = typed;
    const auto bad = [&](const std::string& why) { return error("-o " + typed + ": " + why); };
    if (typed.empty()) return error("-o: an empty file name");
    if (typed == "-") {
        t.standard_output = true;
        return t;
    }
    auto found = conversions(typed);
    if (!found) return bad(found.error().message);
    if (found->size() > 1) return bad("more than one frame number (%d) in the name");
    t.numbered = found->size() == 1;
    const std::string file =
        typed.substr(typed.rfind('/') == std::string::npos ? 0 : typed.rfind('/') + 1);
    if (file.empty()) return bad("names a folder, not a file");
    const std::size_t dot = file.rfind('.');
    if (dot == std::string::npos || dot == 0)
        return bad("no extension (attitude writes " + known_list() +
                   "; a sequence: frame-%04d.png)");
    const std::string extension = ascii_lower(file.substr(dot));
    const auto& known = output_extensions();
    if (std::find(known.begin(), known.end(), extension) == known.end())
        return bad("unknown image type '" + file.substr(dot) + "' (attitude writes " +
                   known_list() + ")");
    if (t.numbered && file.substr(dot).find('%') != std::string::npos)
        return bad("the frame number is in the extension");
    t.animation = media::animation_kind(extension);
    if (t.animation && t.numbered)
        return bad("a " + extension +
                   " file holds every frame, so its name takes no frame number (%d)");
    return t;
}

std::string output_file(const OutputTarget& t, std::size_t index, std::size_t count) {
    if (t.numbered) {
        const Conversion c = conversions(t.typed).value().front();
        char number[32];
        std::snprintf(number, sizeof number, c.zero ? "%0*zu" : "%*zu", c.width, index);
        return unescaped(t.typed.substr(0, c.begin)) + number + unescaped(t.typed.substr(c.end));
    }
    const std::string name = unescaped(t.typed);
    if (count == 1 || t.animation) return name;
    char number[16];
    std::snprintf(number, sizeof number, "-%04zu", index);
    const std::size_t dot = name.rfind('.');  // parse_output made sure the file name has one
    return name.substr(0, dot) + number + name.substr(dot);
}

Result<bool> check_output(const OutputTarget& t, std::size_t count, bool stdout_is_terminal) {
    if (t.standard_output) {
        if (count > 1)
            return error("-o -: standard output takes one image, and this shot has " +
                         std::to_string(count) + " frames (give a name such as frame-%04d.png)");
        if (stdout_is_terminal)
            return error("-o -: standard output is a terminal; redirect it to a file or a pipe");
        return true;
    }
    if (t.animation) {
        if (count < 2)
            return error("-o " + t.typed +
                         ": an animated file needs at least two frames, and this shot has " +
                         std::to_string(count) + " (give --frames N)");
        if (auto ok = check_output_target(output_file(t, 0, 1)); !ok)
            return error("-o " + t.typed + ": " + ok.error().message);
        return true;
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < count; ++i) {
        const std::string file = output_file(t, i, count);
        if (!seen.insert(file).second)
            return error("-o " + t.typed + ": frames " + std::to_string(i) +
                         " and an earlier one would both be " + file);
        if (auto ok = check_output_target(file); !ok)
            return error("-o " + t.typed + ": " + ok.error().message);
    }
    return true;
}

}  // namespace attitude::cli
