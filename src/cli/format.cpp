#include "cli/format.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

namespace attitude::cli {

Json to_json(Vec3 v) {
    return Json::array({v.x, v.y, v.z});
}
Json to_json(Vec4 v) {
    return Json::array({v.x, v.y, v.z, v.w});
}
Json to_json(Quat q) {
    return Json::array({q.w, q.x, q.y, q.z});
}

Json to_json(const Mat3& m) {
    Json rows = Json::array();
    for (int i = 0; i < 3; ++i)
        rows.push_back(Json::array({m(i, 0), m(i, 1), m(i, 2)}));
    return rows;
}

Json to_json(const Mat4& m) {
    Json rows = Json::array();
    for (int i = 0; i < 4; ++i)
        rows.push_back(Json::array({m(i, 0), m(i, 1), m(i, 2), m(i, 3)}));
    return rows;
}

std::string fixed(double value, int width, int decimals) {
    // Anything that would print as zero prints as a positive zero.
    if (std::fabs(value) < 0.5 * std::pow(10.0, -decimals)) value = 0.0;
    char buf[64];
    // Beyond a billion, fixed notation is a wall of digits: use an exponent.
    if (std::fabs(value) >= 1e9)
        std::snprintf(buf, sizeof buf, "%*.*e", width, decimals, value);
    else
        std::snprintf(buf, sizeof buf, "%*.*f", width, decimals, value);
    return buf;
}

std::string vec_text(Vec3 v, int decimals) {
    const int w = decimals + 4;
    return "(" + fixed(v.x, w, decimals) + ", " + fixed(v.y, w, decimals) + ", " +
           fixed(v.z, w, decimals) + ")";
}

std::string quat_text(Quat q, int decimals) {
    const int w = decimals + 3;
    return "[" + fixed(q.w, w, decimals) + ", " + fixed(q.x, w, decimals) + ", " +
           fixed(q.y, w, decimals) + ", " + fixed(q.z, w, decimals) + "]";
}

void print_matrix(std::ostream& out, const std::string& indent, const Mat4& m, int decimals) {
    for (int i = 0; i < 4; ++i) {
        out << indent << "[";
        for (int j = 0; j < 4; ++j)
            out << fixed(m(i, j), decimals + 5, decimals) << (j < 3 ? " " : "");
        out << " ]\n";
    }
}

void print_matrix(std::ostream& out, const std::string& indent, const Mat3& m, int decimals) {
    for (int i = 0; i < 3; ++i) {
        out << indent << "[";
        for (int j = 0; j < 3; ++j)
            out << fixed(m(i, j), decimals + 5, decimals) << (j < 2 ? " " : "");
        out << " ]\n";
    }
}

namespace {
bool clean(Json& j) {
    if (j.is_number_float()) {
        const double v = j.get<double>();
        if (!std::isfinite(v)) return false;
        if (v == 0.0) j = 0.0;
        return true;
    }
    if (j.is_structured())
        for (auto& item : j)
            if (!clean(item)) return false;
    return true;
}
}  // namespace

bool write_json(std::ostream& out, Json j) {
    if (!clean(j)) return false;
    out << j.dump(2) << "\n";
    return true;
}

void print_error(std::ostream& err, const std::string& message) {
    err << "attitude: error: " << message << "\n";
}

}  // namespace attitude::cli
