#include "flexfold/render/Image.h"

#include "flexfold/util/AtomicWrite.h"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace flexfold {

namespace {

constexpr long long kMaxPixels = 1LL << 28;

// libpng reports errors by longjmp. The functions that call setjmp keep only
// trivially destructible locals between setjmp and the calls that may jump,
// so no C++ destructor is skipped; the message is copied into this buffer.
struct PngErrorState {
    char message[256] = {0};
};

void pngError(png_structp png, png_const_charp msg) {
    auto* err = static_cast<PngErrorState*>(png_get_error_ptr(png));
    if (err) {
        std::snprintf(err->message, sizeof(err->message), "%s", msg ? msg : "libpng error");
    }
    png_longjmp(png, 1);
}

void pngWarning(png_structp, png_const_charp) {}

void appendToString(png_structp png, png_bytep data, png_size_t length) {
    static_cast<std::string*>(png_get_io_ptr(png))
        ->append(reinterpret_cast<const char*>(data), length);
}

void noFlush(png_structp) {}

// Encodes the image as PNG bytes appended to *out (the caller's string, so no
// destructor runs between setjmp and a jump). Returns an empty string on
// success, else the libpng message.
std::string encodePng(const Image& image, std::string* out) {
    PngErrorState err;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
    if (!png) return "png_create_write_struct failed";
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        return "png_create_info_struct failed";
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return err.message[0] ? err.message : "libpng error";
    }
    png_set_write_fn(png, out, appendToString, noFlush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 6);
    png_write_info(png, info);
    const std::uint8_t* base = image.rgb.data();
    for (int y = 0; y < image.height; ++y) {
        png_write_row(png, const_cast<png_bytep>(base + static_cast<size_t>(y) * image.width * 3));
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return std::string();
}

// Reads into `out` (already sized by the caller after the header pass).
struct PngReadResult {
    std::string error;
    int width = 0;
    int height = 0;
};

PngReadResult readPngFile(std::FILE* fp, std::vector<std::uint8_t>& pixels) {
    PngReadResult result;
    PngErrorState err;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
    if (!png) {
        result.error = "png_create_read_struct failed";
        return result;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        result.error = "png_create_info_struct failed";
        return result;
    }
    // `rows` is a plain pointer array allocated with png_malloc so that a
    // longjmp leaks nothing that a destructor would have freed. It is set
    // after setjmp and read in the longjmp branch, so it must be volatile
    // (otherwise its value there is indeterminate: LeakSanitizer caught the
    // branch freeing a stale null on a truncated file).
    png_bytepp volatile rows = nullptr;
    png_uint_32 h = 0;
    if (setjmp(png_jmpbuf(png))) {
        if (rows) png_free(png, rows);
        png_destroy_read_struct(&png, &info, nullptr);
        result.error = err.message[0] ? err.message : "libpng error";
        return result;
    }
    png_init_io(png, fp);
    png_read_info(png, info);
    const png_uint_32 w = png_get_image_width(png, info);
    h = png_get_image_height(png, info);
    const int colourType = png_get_color_type(png, info);
    const int bitDepth = png_get_bit_depth(png, info);
    if (static_cast<long long>(w) * h > kMaxPixels) {
        png_destroy_read_struct(&png, &info, nullptr);
        result.error = "image too large";
        return result;
    }
    if (colourType == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (colourType == PNG_COLOR_TYPE_GRAY && bitDepth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (bitDepth == 16) png_set_strip_16(png);
    if (colourType == PNG_COLOR_TYPE_GRAY || colourType == PNG_COLOR_TYPE_GRAY_ALPHA) {
        png_set_gray_to_rgb(png);
    }
    png_color_16 white;
    std::memset(&white, 0, sizeof(white));
    white.red = white.green = white.blue = 255;
    white.gray = 255;
    png_set_background(png, &white, PNG_BACKGROUND_GAMMA_SCREEN, 0, 1.0);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_rowbytes(png, info) != static_cast<size_t>(w) * 3) {
        png_destroy_read_struct(&png, &info, nullptr);
        result.error = "unsupported PNG layout";
        return result;
    }
    pixels.resize(static_cast<size_t>(w) * h * 3);
    rows = static_cast<png_bytepp>(png_malloc(png, sizeof(png_bytep) * (h ? h : 1)));
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = pixels.data() + static_cast<size_t>(y) * w * 3;
    png_read_image(png, rows);
    png_read_end(png, nullptr);
    png_free(png, rows);
    png_destroy_read_struct(&png, &info, nullptr);
    result.width = static_cast<int>(w);
    result.height = static_cast<int>(h);
    return result;
}

void checkSize(int width, int height, const char* what) {
    if (width < 0 || height < 0 ||
        static_cast<long long>(width) * static_cast<long long>(height) > kMaxPixels) {
        throw std::invalid_argument(std::string(what) + ": image size " + std::to_string(width) +
                                    " x " + std::to_string(height) +
                                    " is not allowed (each side >= 0, at most 2^28 pixels)");
    }
}

// Box-filter weights of target cell [i*scale, (i+1)*scale) over source pixels.
struct Footprint {
    int first = 0;
    std::vector<double> weights;
};

std::vector<Footprint> footprints(int src, int dst) {
    std::vector<Footprint> out(static_cast<size_t>(dst));
    const double scale = static_cast<double>(src) / dst;
    for (int i = 0; i < dst; ++i) {
        const double a = i * scale;
        const double b = (i + 1) * scale;
        int first = static_cast<int>(std::floor(a));
        int last = static_cast<int>(std::ceil(b)) - 1;
        if (last >= src) last = src - 1;
        if (first > last) first = last;
        Footprint& fp = out[static_cast<size_t>(i)];
        fp.first = first;
        double total = 0;
        for (int s = first; s <= last; ++s) {
            const double lo = std::max(a, static_cast<double>(s));
            const double hi = std::min(b, static_cast<double>(s + 1));
            const double w = std::max(0.0, hi - lo);
            fp.weights.push_back(w);
            total += w;
        }
        if (total <= 0) {
            fp.weights.assign(fp.weights.size(), 0.0);
            fp.weights[0] = 1.0;
            total = 1.0;
        }
        for (double& w : fp.weights) w /= total;
    }
    return out;
}

}  // namespace

Image::Image(int w, int h, std::array<std::uint8_t, 3> fill) {
    checkSize(w, h, "Image");
    width = w;
    height = h;
    rgb.resize(static_cast<size_t>(w) * h * 3);
    for (size_t i = 0; i < rgb.size(); i += 3) {
        rgb[i] = fill[0];
        rgb[i + 1] = fill[1];
        rgb[i + 2] = fill[2];
    }
}

std::array<std::uint8_t, 3> Image::getPixel(int x, int y) const {
    if (x < 0 || y < 0 || x >= width || y >= height) {
        throw std::out_of_range("Image::getPixel: pixel (" + std::to_string(x) + ", " +
                                std::to_string(y) + ") is outside the " + std::to_string(width) +
                                " x " + std::to_string(height) + " image");
    }
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

void Image::setPixel(int x, int y, std::array<std::uint8_t, 3> c) {
    if (x < 0 || y < 0 || x >= width || y >= height) {
        throw std::out_of_range("Image::setPixel: pixel (" + std::to_string(x) + ", " +
                                std::to_string(y) + ") is outside the " + std::to_string(width) +
                                " x " + std::to_string(height) + " image");
    }
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    rgb[i] = c[0];
    rgb[i + 1] = c[1];
    rgb[i + 2] = c[2];
}

void Image::writePng(const std::string& path) const {
    if (width <= 0 || height <= 0 ||
        rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3) {
        throw std::runtime_error("Image::writePng('" + path + "'): the image is empty or its " +
                                 "pixel buffer does not match " + std::to_string(width) + " x " +
                                 std::to_string(height));
    }
    // Encoded in memory, then written whole or not at all: a unique temporary
    // name, the system's reason on failure (e.g. "No space left on device"),
    // the temporary removed and an earlier file left untouched.
    std::string bytes;
    const std::string error = encodePng(*this, &bytes);
    if (!error.empty())
        throw std::runtime_error("Image::writePng: encoding '" + path + "' failed (" + error +
                                 "); it was not written");
    writeFileAtomically(path, bytes);
}

Image Image::readPng(const std::string& path) {
    std::FILE* fp = std::fopen(path.c_str(), "rb");
    if (!fp) {
        throw std::runtime_error("Image::readPng: cannot open '" + path + "' (" +
                                 std::strerror(errno) + ")");
    }
    unsigned char signature[8];
    if (std::fread(signature, 1, 8, fp) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
        std::fclose(fp);
        throw std::runtime_error("Image::readPng: '" + path + "' is not a PNG file");
    }
    std::rewind(fp);
    Image image;
    const PngReadResult r = readPngFile(fp, image.rgb);
    std::fclose(fp);
    if (!r.error.empty()) {
        throw std::runtime_error("Image::readPng: cannot read '" + path + "' (" + r.error + ")");
    }
    image.width = r.width;
    image.height = r.height;
    return image;
}

Image Image::resized(int newWidth, int newHeight) const {
    if (newWidth <= 0 || newHeight <= 0) {
        throw std::invalid_argument("Image::resized: target size " + std::to_string(newWidth) +
                                    " x " + std::to_string(newHeight) +
                                    " is not allowed (both must be > 0)");
    }
    checkSize(newWidth, newHeight, "Image::resized");
    if (width <= 0 || height <= 0) {
        throw std::invalid_argument("Image::resized: the source image is empty");
    }
    const std::vector<Footprint> fx = footprints(width, newWidth);
    const std::vector<Footprint> fy = footprints(height, newHeight);
    // Horizontal pass into doubles, then vertical pass.
    std::vector<double> tmp(static_cast<size_t>(newWidth) * height * 3, 0.0);
    for (int y = 0; y < height; ++y) {
        const std::uint8_t* row = rgb.data() + static_cast<size_t>(y) * width * 3;
        double* out = tmp.data() + static_cast<size_t>(y) * newWidth * 3;
        for (int x = 0; x < newWidth; ++x) {
            const Footprint& f = fx[static_cast<size_t>(x)];
            double acc[3] = {0, 0, 0};
            for (size_t k = 0; k < f.weights.size(); ++k) {
                const std::uint8_t* p =
                    row + static_cast<size_t>(f.first + static_cast<int>(k)) * 3;
                acc[0] += f.weights[k] * p[0];
                acc[1] += f.weights[k] * p[1];
                acc[2] += f.weights[k] * p[2];
            }
            out[3 * x] = acc[0];
            out[3 * x + 1] = acc[1];
            out[3 * x + 2] = acc[2];
        }
    }
    Image result(newWidth, newHeight);
    for (int y = 0; y < newHeight; ++y) {
        const Footprint& f = fy[static_cast<size_t>(y)];
        for (int x = 0; x < newWidth; ++x) {
            double acc[3] = {0, 0, 0};
            for (size_t k = 0; k < f.weights.size(); ++k) {
                const double* p =
                    tmp.data() +
                    (static_cast<size_t>(f.first + static_cast<int>(k)) * newWidth + x) * 3;
                acc[0] += f.weights[k] * p[0];
                acc[1] += f.weights[k] * p[1];
                acc[2] += f.weights[k] * p[2];
            }
            std::uint8_t* o = result.rgb.data() + (static_cast<size_t>(y) * newWidth + x) * 3;
            for (int c = 0; c < 3; ++c) {
                const double v = std::floor(acc[c] + 0.5);
                o[c] = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
            }
        }
    }
    return result;
}

}  // namespace flexfold
