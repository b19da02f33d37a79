// png.cpp: in-memory PNG encoding/decoding with stb (see offscreen.h). The stb implementations
// live in this one translation unit.
// Third-party single-header code: its warnings are not ours.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#define STBI_ONLY_PNG
#include <stb_image.h>
#pragma GCC diagnostic pop

#include <stdexcept>
#include <string>

#include "motion/error.h"
#include "motion/file_io.h"
#include "renderer/offscreen.h"

namespace tv {
namespace {

void append_bytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
}

}  // namespace

std::string encode_png(const Image& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
        throw std::runtime_error("encode_png: inconsistent image");
    std::string bytes;
    if (!stbi_write_png_to_func(&append_bytes, &bytes, image.width, image.height, 3, image.rgb.data(), image.width * 3))
        throw std::runtime_error("encode_png: stb_image_write failed");
    return bytes;
}

Image decode_png(const std::string& bytes, const std::string& what) {
    int w = 0, h = 0, channels = 0;
    unsigned char* data = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                                static_cast<int>(bytes.size()), &w, &h, &channels, 3);
    if (!data) throw InputError(what + ": not a readable PNG (" + stbi_failure_reason() + ")");
    Image image;
    image.width = w;
    image.height = h;
    image.rgb.assign(data, data + static_cast<size_t>(w) * h * 3);
    stbi_image_free(data);
    return image;
}

void write_png(const std::string& path, const Image& image) { write_file_atomically(path, encode_png(image)); }

}  // namespace tv
