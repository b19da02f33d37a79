// offscreen.h: rendering into a framebuffer object and reading it back as an image, the headless
// half of the renderer (snapshots, frame sequences, video, golden tests, the render benchmark).
//
// Works on any current GL 3.3 context (OSMesa headless, or the window's, e.g. for screenshots).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tv {

// An 8-bit RGB image, rows top to bottom (the order of PNG files; glReadPixels' bottom-up rows
// are flipped on read).
struct Image {
    int width = 0;
    int height = 0;
    std::vector<std::uint8_t> rgb;  // width * height * 3
};

// A colour + depth FBO of a fixed size. Throws std::runtime_error when the FBO is incomplete.
class OffscreenTarget {
public:
    OffscreenTarget(int width, int height);
    ~OffscreenTarget();
    OffscreenTarget(const OffscreenTarget&) = delete;
    OffscreenTarget& operator=(const OffscreenTarget&) = delete;

    int width() const { return width_; }
    int height() const { return height_; }
    // Binds the FBO for drawing (and sets the viewport).
    void bind();
    // Reads the colour buffer back (waits for the GPU), flipped to top-down rows.
    Image read();
    // Blocks until all drawing into the target has finished (glFinish), for timings.
    void finish();

private:
    int width_, height_;
    unsigned fbo_ = 0, color_ = 0, depth_ = 0;
};

// PNG encoding/decoding in memory (stb_image_write / stb_image). decode_png throws InputError
// naming `what` when the bytes are not a PNG; alpha is dropped, grey expanded.
std::string encode_png(const Image& image);
Image decode_png(const std::string& bytes, const std::string& what);
// encode_png + tv::write_file_atomically: never a half-written PNG.
void write_png(const std::string& path, const Image& image);

}  // namespace tv
