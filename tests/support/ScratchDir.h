#pragma once
// A scratch folder of this test process, removed when the object goes (for
// the usual file-scope object: when the process exits), so that tests run in
// parallel by CTest, or again after a run that was killed, never share files.
#include <stdlib.h>  // mkdtemp

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace flexfold {
namespace test {

class ScratchDir {
public:
    /** Makes a new, empty folder TMPDIR/<prefix>XXXXXX (mkdtemp: a name no
     * other process or earlier run holds). Throws std::runtime_error if it
     * cannot. */
    explicit ScratchDir(const std::string& prefix) {
        const std::string pattern =
            (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
        std::vector<char> name(pattern.begin(), pattern.end());
        name.push_back('\0');
        if (!::mkdtemp(name.data()))
            throw std::runtime_error("ScratchDir: cannot make a folder '" + pattern +
                                     "': " + std::strerror(errno));
        path_ = name.data();
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;

    /** The folder itself. */
    std::string getPath() const { return path_.string(); }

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
