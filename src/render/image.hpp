// Image: an 8-bit RGBA picture in host memory (row 0 at the top), the drawing the preview needs on the
// CPU (rectangles, blits, box downsampling), and PNG output through stb_image_write.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace aiw {

using Rgb = std::array<uint8_t, 3>;

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;  // width * height * 4, row-major from the top

  Image() = default;
  Image(int w, int h, Rgb fill = {255, 255, 255});
  uint8_t* at(int x, int y) { return &rgba[(size_t(y) * width + x) * 4]; }
  const uint8_t* at(int x, int y) const { return &rgba[(size_t(y) * width + x) * 4]; }
  Rgb rgb(int x, int y) const {
    const uint8_t* p = at(x, y);
    return {p[0], p[1], p[2]};
  }
};

// Fills the rectangle [x, x+w) x [y, y+h), clipped to the image.
void fill_rect(Image& img, int x, int y, int w, int h, Rgb color);
// Copies `src` with its top-left corner at (x, y), clipped.
void blit(Image& dst, const Image& src, int x, int y);
// Mean of each factor x factor block (factor >= 1; the size must divide).
Image downsample(const Image& src, int factor);
// Writes a PNG (RGB, no alpha). Throws aiw::Error(Output) naming the file when it cannot be written.
void write_png(const Image& img, const std::string& path);
// The PNG that write_png writes, as bytes. Throws aiw::Error(Output) when it cannot be encoded.
std::string encode_png(const Image& img);

}  // namespace aiw
