#pragma once
// Memory measurements for the tests that check that long runs (renders,
// video assembly, study sweeps, long scenarios) stay in bounded memory
// (test code only, Linux /proc):
//  - residentBytes(), peakResidentBytes(): this process's resident set
//    size, now and at its peak;
//  - ChildPeakMemory: the peak resident set size of each child process
//    (such as ffmpeg) that this process starts while the probe lives.
#include <dirent.h>
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace flexfold {
namespace test {

/** Resident set size [bytes] of this process (/proc/self/statm), read after
 * malloc_trim() has returned the heap's free pages to the system, so that
 * memory that is freed but still cached by the allocator does not count and
 * what remains is memory some object still holds. */
inline long long residentBytes() {
    malloc_trim(0);
    std::ifstream in("/proc/self/statm");
    long long size = 0, resident = 0;
    in >> size >> resident;
    return resident * static_cast<long long>(sysconf(_SC_PAGESIZE));
}

/** Peak resident set size [bytes] of this process so far (VmHWM of
 * /proc/self/status: the kernel's high-water mark, which never decreases). */
inline long long peakResidentBytes() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, 6, "VmHWM:") == 0) return std::atoll(line.c_str() + 6) * 1024;
    }
    return -1;
}

/** Peak resident memory of the child processes named `name` (their command
 * name after exec, e.g. "ffmpeg") that this process starts while the probe
 * lives. A thread polls /proc every few milliseconds and keeps, per child,
 * the largest VmHWM (the kernel's high-water mark of the resident set,
 * which never decreases), so a child's peak is seen as long as the child
 * lives through at least one poll after reaching it. The parent's own
 * getrusage(RUSAGE_CHILDREN) cannot be used: a child started with
 * posix_spawn (vfork) is charged the parent's high-water mark at exec. */
class ChildPeakMemory {
public:
    explicit ChildPeakMemory(std::string name) : name_(std::move(name)), parent_(getpid()) {
        poller_ = std::thread([this] {
            while (!stop_) {
                poll();
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
        });
    }
    ~ChildPeakMemory() { stop(); }
    ChildPeakMemory(const ChildPeakMemory&) = delete;
    ChildPeakMemory& operator=(const ChildPeakMemory&) = delete;

    /** Stops polling; the peaks [bytes] of the children seen, in the order
     * in which they were first seen. */
    std::vector<long long> stop() {
        if (poller_.joinable()) {
            stop_ = true;
            poller_.join();
        }
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<long long> peaks;
        for (const auto& pid : order_) peaks.push_back(peak_.at(pid));
        return peaks;
    }

private:
    void poll() {
        DIR* proc = opendir("/proc");
        if (!proc) return;
        while (dirent* e = readdir(proc)) {
            const char* n = e->d_name;
            if (*n < '1' || *n > '9') continue;
            const std::string dir = std::string("/proc/") + n;
            std::ifstream status(dir + "/status");
            std::string line, procName;
            long long ppid = -1, hwm_kB = -1;
            while (std::getline(status, line)) {
                if (line.compare(0, 5, "Name:") == 0) {
                    std::istringstream(line.substr(5)) >> procName;
                    if (procName != name_) break;
                } else if (line.compare(0, 5, "PPid:") == 0) {
                    ppid = std::atoll(line.c_str() + 5);
                    if (ppid != parent_) break;
                } else if (line.compare(0, 6, "VmHWM:") == 0) {
                    hwm_kB = std::atoll(line.c_str() + 6);
                    break;
                }
            }
            if (procName != name_ || ppid != parent_ || hwm_kB < 0) continue;
            const long pid = std::atol(n);
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = peak_.find(pid);
            if (it == peak_.end()) {
                order_.push_back(pid);
                peak_[pid] = hwm_kB * 1024;
            } else {
                it->second = std::max(it->second, hwm_kB * 1024);
            }
        }
        closedir(proc);
    }

    const std::string name_;
    const pid_t parent_;
    std::atomic<bool> stop_{false};
    std::mutex mutex_;
    std::vector<long> order_;
    std::map<long, long long> peak_;
    std::thread poller_;
};

}  // namespace test
}  // namespace flexfold
