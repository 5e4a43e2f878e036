// ASCII case for names the user types or the system reports: file
// extensions, device names. Only A-Z change, whatever the C locale, so a
// UTF-8 name passes through untouched.
#pragma once

#include <string>

namespace attitude {

inline std::string ascii_lower(std::string s) {
    for (char& c : s)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return s;
}

}  // namespace attitude
