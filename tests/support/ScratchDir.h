#pragma once
// A scratch folder of this test process, removed when the process exits, so
// that tests run in parallel by CTest never share files.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace flexfold {
namespace test {

class ScratchDir {
public:
    explicit ScratchDir(const std::string& prefix)
        : path_(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))) {}
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;

    /** An empty folder `name` inside (emptied if it was there). */
    std::string freshDir(const std::string& name) const {
        const std::filesystem::path dir = path_ / name;
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        return dir.string();
    }

private:
    std::filesystem::path path_;
};

}  // namespace test
}  // namespace flexfold
