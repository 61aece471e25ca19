#include "png_file.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace hnuss::viewer {

namespace {

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

void writePng(const std::string& path, int width, int height, const std::vector<uint8_t>& rgba) {
    if (rgba.size() != size_t(width) * size_t(height) * 4)
        throw std::runtime_error(path + ": internal error: pixel data does not match " +
                                 std::to_string(width) + "x" + std::to_string(height));
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
    if (!file) throw std::runtime_error(path + ": cannot open for writing (" + std::strerror(errno) + ")");

    // libpng reports errors by longjmp; png_image (the simplified API) hides that and its state.
    png_image image;
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
    image.width = png_uint_32(width);
    image.height = png_uint_32(height);
    image.format = PNG_FORMAT_RGBA;
    const int ok = png_image_write_to_stdio(&image, file.get(), 0, rgba.data(), 0, nullptr);
    const std::string message = image.message;
    png_image_free(&image);
    if (!ok) throw std::runtime_error(path + ": cannot write the PNG (" + message + ")");
    std::FILE* f = file.release();
    if (std::fclose(f) != 0) throw std::runtime_error(path + ": write failed (" + std::strerror(errno) + ")");
}

}  // namespace hnuss::viewer
