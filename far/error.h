#pragma once
// One exception type for every input or usage problem. The message is a single line that names
// the offending place (file:line, vertex, edge, face) so that the CLI can print it unchanged.
#include <stdexcept>
#include <string>

namespace hnuss::far {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace hnuss::far
