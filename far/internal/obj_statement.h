#pragma once
// Pieces of OBJ reading shared by the reader (far/obj_io.cpp) and its tag reader (obj_tags.cpp):
// the error reporter of the statement being read, number and tag-count parsing with one-line
// messages, and how tokens are quoted in them.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace hnuss::far::obj {

constexpr int64_t kMaxCount = std::numeric_limits<int>::max();

// What writeObj puts first and last: "# hnuss: V vertices, F faces, T interval tags" and the end
// line. A file that starts with the first must end with the second and hold those counts.
constexpr const char* kHeaderPrefix = "# hnuss:";
constexpr const char* kEndLine = "# hnuss: end";

// Throws "FILE:LINE: what" for the statement being read (the reader keeps errors in line order).
class Reporter {
public:
    [[noreturn]] virtual void fail(const std::string& what) const = 0;
    virtual int line() const = 0;
    virtual const std::string& sourceName() const = 0;

protected:
    ~Reporter() = default;
};

// A token as shown in a message: bounded length, printable characters only (one-line messages).
std::string printable(std::string_view token);
std::string quote(std::string_view token);

// A finite number; an integer within +-(2^31-1) (int64 so that messages name absurd values
// exactly); "numInts/numFloats/numStrings", three non-negative integers. `where` names the
// statement in messages.
double parseReal(std::string_view t, const char* where, const Reporter& at);
int64_t parseInt(std::string_view t, const char* where, const Reporter& at);
std::array<int64_t, 3> parseTagCounts(std::string_view c, const Reporter& at);

}  // namespace hnuss::far::obj
