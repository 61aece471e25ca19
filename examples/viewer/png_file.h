#pragma once
// PNG files through libpng: 8-bit RGBA, rows top to bottom.
#include <cstdint>
#include <string>
#include <vector>

namespace hnuss::viewer {

// Throws std::runtime_error naming the file on any failure.
void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba);

}  // namespace hnuss::viewer
