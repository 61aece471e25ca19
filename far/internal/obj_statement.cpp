#include "obj_statement.h"

#include <charconv>
#include <cmath>
#include <system_error>

namespace hnuss::far::obj {

std::string printable(std::string_view token) {
    constexpr size_t kMax = 40;
    std::string s;
    for (size_t i = 0; i < token.size() && i < kMax; ++i) {
        unsigned char c = static_cast<unsigned char>(token[i]);
        s += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
    }
    if (token.size() > kMax) s += "...";
    return s;
}

std::string quote(std::string_view token) { return "'" + printable(token) + "'"; }

double parseReal(std::string_view t, const char* where, const Reporter& at) {
    std::string_view u = t;
    // from_chars rejects a leading '+', which OBJ writers occasionally emit.
    if (u.size() > 1 && u[0] == '+' && u[1] != '-' && u[1] != '+') u.remove_prefix(1);
    double v = 0;
    auto r = std::from_chars(u.data(), u.data() + u.size(), v);
    if (r.ec == std::errc::result_out_of_range)
        at.fail("number " + quote(t) + " out of range in " + where);
    if (r.ec != std::errc() || r.ptr != u.data() + u.size())
        at.fail("malformed number " + quote(t) + " in " + where);
    if (!std::isfinite(v)) at.fail("non-finite number " + quote(t) + " in " + where);
    return v;
}

int64_t parseInt(std::string_view t, const char* where, const Reporter& at) {
    std::string_view u = t;
    if (u.size() > 1 && u[0] == '+' && u[1] != '-' && u[1] != '+') u.remove_prefix(1);
    int64_t v = 0;
    auto r = std::from_chars(u.data(), u.data() + u.size(), v);
    if (r.ec == std::errc::result_out_of_range ||
        (r.ec == std::errc() && r.ptr == u.data() + u.size() &&
         (v > kMaxCount || v < -kMaxCount)))
        at.fail("integer " + quote(t) + " out of range in " + where);
    if (r.ec != std::errc() || r.ptr != u.data() + u.size())
        at.fail("malformed integer " + quote(t) + " in " + where);
    return v;
}

// "numInts/numFloats/numStrings": exactly three non-negative integers.
std::array<int64_t, 3> parseTagCounts(std::string_view c, const Reporter& at) {
    std::array<int64_t, 3> counts = {-1, -1, -1};
    {
        size_t pos = 0;
        int k = 0;
        for (; k < 3; ++k) {
            size_t slash = c.find('/', pos);
            std::string_view part =
                c.substr(pos, slash == std::string_view::npos ? c.npos : slash - pos);
            auto r = std::from_chars(part.data(), part.data() + part.size(), counts[k]);
            if (part.empty() || r.ec != std::errc() || r.ptr != part.data() + part.size() ||
                counts[k] < 0)
                break;
            if (slash == std::string_view::npos) {
                if (k != 2) break;
                k = 3;
                break;
            }
            if (k == 2) break;  // a fourth part ("2/1/0/x")
            pos = slash + 1;
        }
        if (k != 3)
            at.fail("malformed tag counts " + quote(c) + " (expected ints/floats/strings)");
    }
    return counts;
}

}  // namespace hnuss::far::obj
