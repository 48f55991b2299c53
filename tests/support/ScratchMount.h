#pragma once
// A small tmpfs mounted for a test (root only; mount(2) needs CAP_SYS_ADMIN),
// unmounted and removed at the end: a real full or read-only filesystem.
#include <sys/mount.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace flexfold {
namespace test {

struct ScratchMount {
    std::string dir;
    bool mounted = false;
    /** Mounts a tmpfs of sizeKiB at a new folder `dir`; mounted says whether it worked. */
    ScratchMount(const std::string& path, int sizeKiB) : dir(path) {
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        if (::geteuid() != 0) return;
        const std::string opts = "size=" + std::to_string(sizeKiB) + "k,mode=0755";
        mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, opts.c_str()) == 0;
    }
    /** Remounts read-only. */
    bool makeReadOnly() const {
        return mounted &&
               ::mount("tmpfs", dir.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0;
    }
    ~ScratchMount() {
        if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

/** Names in `dir` that contain ".tmp". */
inline std::vector<std::string> temporaryFilesIn(const std::string& dir) {
    std::vector<std::string> t;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp") != std::string::npos)
            t.push_back(e.path().filename().string());
    return t;
}

/** Fills the filesystem of `dir` with one file until about `leaveKiB` are free. */
inline void fillUp(const std::string& dir, int leaveKiB) {
    const auto space = std::filesystem::space(dir);
    const long long fill = (long long)space.available - 1024LL * leaveKiB;
    if (fill <= 0) return;
    FILE* f = std::fopen((dir + "/filler").c_str(), "wb");
    if (!f) return;
    std::string block(4096, 'x');
    for (long long done = 0; done + 4096 <= fill; done += 4096)
        if (std::fwrite(block.data(), 1, block.size(), f) != block.size()) break;
    std::fclose(f);
}

}  // namespace test
}  // namespace flexfold
