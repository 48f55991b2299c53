// Image: PNG round trip, deterministic bytes, atomic writes, clear errors,
// area-averaging resize.
#include "flexfold/render/Image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace {

using flexfold::Image;
namespace fs = std::filesystem;

// Per process, so that tests run in parallel by CTest never share files;
// removed when the process exits.
struct TempDir {
    fs::path path =
        fs::temp_directory_path() / ("flexfold-image-test-" + std::to_string(::getpid()));
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};
const TempDir kTempDir;

std::string tempDir() {
    const fs::path& dir = kTempDir.path;
    fs::create_directories(dir);
    return dir.string();
}

std::string fileBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Image pattern(int w, int h) {
    Image img(w, h);
    unsigned state = 12345u;
    for (auto& b : img.rgb) {
        state = state * 1103515245u + 12345u;
        b = static_cast<std::uint8_t>(state >> 16);
    }
    return img;
}

TEST(Image, ConstructionFillsAndIndexesTopRowFirst) {
    Image img(3, 2, {10, 20, 30});
    EXPECT_EQ(img.rgb.size(), 18u);
    EXPECT_EQ(img.getPixel(2, 1), (std::array<std::uint8_t, 3>{10, 20, 30}));
    img.setPixel(1, 0, {1, 2, 3});
    EXPECT_EQ(img.rgb[3], 1);  // row 0 (top), column 1
    EXPECT_EQ(img.rgb[5], 3);
    EXPECT_THROW(img.getPixel(3, 0), std::out_of_range);
    EXPECT_THROW(img.setPixel(0, -1, {0, 0, 0}), std::out_of_range);
    EXPECT_THROW(Image(-1, 2), std::invalid_argument);
}

TEST(Image, PngRoundTripIsExact) {
    const Image img = pattern(37, 23);  // odd sizes on purpose
    const std::string path = tempDir() + "/roundtrip.png";
    img.writePng(path);
    const Image back = Image::readPng(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_TRUE(back == img);
}

TEST(Image, SamePixelsGiveTheSamePngBytes) {
    const Image img = pattern(64, 48);
    const std::string a = tempDir() + "/same1.png", b = tempDir() + "/same2.png";
    img.writePng(a);
    img.writePng(b);
    EXPECT_EQ(fileBytes(a), fileBytes(b));
    EXPECT_EQ(fileBytes(a).substr(1, 3), "PNG");
}

TEST(Image, WritingIsAtomicAndLeavesNoTemporaryFile) {
    const std::string path = tempDir() + "/atomic.png";
    fs::remove(path);
    pattern(8, 8).writePng(path);
    EXPECT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(path + ".tmp"));
    // Overwriting replaces the file whole.
    const Image second(8, 8, {1, 2, 3});
    second.writePng(path);
    EXPECT_TRUE(Image::readPng(path) == second);
    EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(Image, BadPathThrowsNamingThePath) {
    const std::string bad = tempDir() + "/no-such-folder/x.png";
    try {
        pattern(4, 4).writePng(bad);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(bad + ".tmp"));
    // Writing onto a directory fails at the rename and cleans up.
    const std::string dirAsFile = tempDir() + "/a-directory";
    fs::create_directories(dirAsFile);
    EXPECT_THROW(pattern(4, 4).writePng(dirAsFile), std::runtime_error);
    EXPECT_FALSE(fs::exists(dirAsFile + ".tmp"));
    EXPECT_THROW(Image().writePng(tempDir() + "/empty.png"), std::runtime_error);
}

TEST(Image, ReadingMissingOrNonPngFilesThrowsNamingThePath) {
    const std::string missing = tempDir() + "/missing.png";
    fs::remove(missing);
    try {
        Image::readPng(missing);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
    const std::string text = tempDir() + "/not-a.png";
    { std::ofstream(text) << "hello, this is not a PNG file"; }
    try {
        Image::readPng(text);
        FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("not a PNG"), std::string::npos) << e.what();
    }
    // A truncated PNG is an error, not a crash.
    const std::string good = tempDir() + "/good.png", cut = tempDir() + "/cut.png";
    pattern(32, 32).writePng(good);
    const std::string bytes = fileBytes(good);
    { std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2); }
    EXPECT_THROW(Image::readPng(cut), std::runtime_error);
}

TEST(Image, ResizeAveragesAreas) {
    Image img(4, 2);
    // Left 2x2 block: values 0, 10, 20, 30 (red); right block all 100.
    img.setPixel(0, 0, {0, 0, 0});
    img.setPixel(1, 0, {10, 0, 0});
    img.setPixel(0, 1, {20, 0, 0});
    img.setPixel(1, 1, {30, 0, 0});
    for (int y = 0; y < 2; ++y)
        for (int x = 2; x < 4; ++x) img.setPixel(x, y, {100, 50, 25});
    const Image half = img.resized(2, 1);
    EXPECT_EQ(half.getPixel(0, 0)[0], 15);
    EXPECT_EQ(half.getPixel(1, 0), (std::array<std::uint8_t, 3>{100, 50, 25}));
    // Non-integer factor: a uniform image stays uniform.
    const Image flat(7, 5, {40, 80, 120});
    const Image r = flat.resized(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x)
            EXPECT_EQ(r.getPixel(x, y), (std::array<std::uint8_t, 3>{40, 80, 120}));
    EXPECT_THROW(flat.resized(0, 3), std::invalid_argument);
}

}  // namespace
