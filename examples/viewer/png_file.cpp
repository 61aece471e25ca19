#include "png_file.h"

#include <png.h>

#include <cstring>
#include <stdexcept>
#include <vector>

#include "examples/common/output_file.h"
#include "far/error.h"

namespace hnuss::viewer {

void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
    if (rgba.size() != size_t(width) * size_t(height) * 4)
        throw std::runtime_error(path + ": internal error: pixel data does not match " +
                                 std::to_string(width) + "x" + std::to_string(height));
    // libpng reports errors by longjmp; png_image (the simplified API) hides that and its state.
    // Encoded in memory, then written as a whole (never in place: examples/common/output_file.h).
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(width);
    image.height = png_uint_32(height);
    image.format = PNG_FORMAT_RGBA;
    png_alloc_size_t bytes = 0;
    int ok = png_image_write_to_memory(&image, nullptr, &bytes, 0, rgba.data(), 0, nullptr);
    std::vector<unsigned char> encoded(ok ? bytes : 0);
    if (ok) ok = png_image_write_to_memory(&image, encoded.data(), &bytes, 0, rgba.data(), 0, nullptr);
    const std::string message = image.message;
    png_image_free(&image);
    if (!ok) throw std::runtime_error(path + ": cannot write the PNG (" + message + ")");
    try {
        tools::OutputFile file(path);
        file.buffer().assign(reinterpret_cast<const char*>(encoded.data()), bytes);
        file.commit();
    } catch (const far::Error& e) {
        throw std::runtime_error(e.what());
    }
}

}  // namespace hnuss::viewer
