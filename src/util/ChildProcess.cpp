#include "flexfold/util/ChildProcess.h"
#include "util/Require.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace flexfold {

namespace {

using Clock = std::chrono::steady_clock;

/** A file descriptor, closed when it goes out of scope. */
class FileDescriptor {
public:
    explicit FileDescriptor(int fd = -1) : fd_(fd) {}
    ~FileDescriptor() {
        if (fd_ >= 0) ::close(fd_);
    }
    FileDescriptor(const FileDescriptor&) = delete;
    FileDescriptor& operator=(const FileDescriptor&) = delete;
    int get() const { return fd_; }
    void reset(int fd) {
        if (fd_ >= 0) ::close(fd_);
        fd_ = fd;
    }

private:
    int fd_;
};

/** posix_spawn's file actions and attributes, destroyed with the object. */
class SpawnSetup {
public:
    SpawnSetup() {
        posix_spawn_file_actions_init(&actions);
        posix_spawnattr_init(&attributes);
    }
    ~SpawnSetup() {
        posix_spawn_file_actions_destroy(&actions);
        posix_spawnattr_destroy(&attributes);
    }
    SpawnSetup(const SpawnSetup&) = delete;
    SpawnSetup& operator=(const SpawnSetup&) = delete;
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attributes;
};

bool isExecutableFile(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
           ::access(path.c_str(), X_OK) == 0;
}

std::string quoteArgument(const std::string& a) {
    if (!a.empty() && a.find_first_of(" \t\n'\"\\;&|<>()[]*?$`{}#~!") == std::string::npos)
        return a;
    std::string q = "'";
    for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

void checkOptions(const ChildProcessOptions& o) {
    using internal::require;
    require(!o.program.empty(), "runChildProcess: the program is empty (a path or a name on PATH)");
    require(std::isfinite(o.timeout_s) && o.timeout_s >= 0,
            "runChildProcess: timeout " + internal::formatNumber(o.timeout_s) +
                " s is not allowed (>= 0; 0 = no limit)");
    require(o.stdinFile.empty() || !o.stdinText,
            "runChildProcess: both a standard input file ('" + o.stdinFile +
                "') and a standard input text are given (at most one)");
    require(o.logFile.empty() || !o.captureOutput,
            "runChildProcess: both a log file ('" + o.logFile +
                "') and captureOutput are given (at most one)");
    for (const std::string& e : o.environment) {
        const auto eq = e.find('=');
        require(eq != std::string::npos && eq > 0,
                "runChildProcess: environment entry '" + e + "' is not NAME=value");
    }
}

/** The caller's environment with `overrides` (NAME=value) set. */
std::vector<std::string> mergedEnvironment(const std::vector<std::string>& overrides) {
    std::vector<std::string> env;
    const auto nameOf = [](const std::string& e) { return e.substr(0, e.find('=')); };
    for (char** e = environ; e && *e; ++e) {
        const std::string entry = *e;
        const bool replaced =
            std::any_of(overrides.begin(), overrides.end(),
                        [&](const std::string& o) { return nameOf(o) == nameOf(entry); });
        if (!replaced) env.push_back(entry);
    }
    env.insert(env.end(), overrides.begin(), overrides.end());
    return env;
}

/** A memory file (no name in any file system) holding `text`, read from its
 * start. */
int memoryFileWith(const std::string& text) {
    const int fd = ::memfd_create("flexfold-child-stdin", MFD_CLOEXEC);
    if (fd < 0) return -1;
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int err = errno;
            ::close(fd);
            errno = err;
            return -1;
        }
        done += std::size_t(n);
    }
    if (::lseek(fd, 0, SEEK_SET) != 0) {
        const int err = errno;
        ::close(fd);
        errno = err;
        return -1;
    }
    return fd;
}

std::string readWholeFile(int fd) {
    std::string s;
    char buf[4096];
    for (off_t at = 0;;) {
        const ssize_t n = ::pread(fd, buf, sizeof buf, at);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        s.append(buf, std::size_t(n));
        at += n;
    }
    return s;
}

/** Waits for pid without a time limit; false (errno set) if waitpid fails. */
bool waitBlocking(pid_t pid, int& status) {
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return false;
    return true;
}

ChildProcessResult notStarted(const std::string& commandLine, int err, const std::string& what) {
    ChildProcessResult r;
    r.ending = ChildProcessResult::Ending::NotStarted;
    r.errorNumber = err;
    r.message = commandLine + ": " + what;
    return r;
}

/** The child's standard input and (unless inherited) output. Every
 * descriptor is close-on-exec, so that programs started at the same time
 * from other threads do not inherit it; dup2 onto 0, 1, 2 clears the flag
 * for this child only. */
struct Streams {
    FileDescriptor input, output;
    int error = 0;  ///< errno of what could not be opened
    /** Opens them; "" or what could not be opened and why. */
    std::string open(const ChildProcessOptions& o) {
        const std::string inputName = o.stdinText           ? "(a memory file)"
                                      : o.stdinFile.empty() ? "/dev/null"
                                                            : o.stdinFile;
        input.reset(o.stdinText ? memoryFileWith(*o.stdinText)
                                : ::open(inputName.c_str(), O_RDONLY | O_CLOEXEC));
        if (input.get() < 0) {
            error = errno;
            return "cannot open its standard input '" + inputName + "': " + std::strerror(error);
        }
        if (o.captureOutput)
            output.reset(::memfd_create("flexfold-child-output", MFD_CLOEXEC));
        else if (!o.logFile.empty())
            output.reset(::open(o.logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
        else
            return "";
        if (output.get() < 0) {
            error = errno;
            return "cannot open its log file '" +
                   (o.captureOutput ? std::string("(a memory file)") : o.logFile) +
                   "': " + std::strerror(error);
        }
        return "";
    }
};

/** The file actions and attributes of the spawn: the streams, the working
 * directory, no signal blocked (whatever the calling thread blocks), SIGPIPE
 * at its default, and a process group of its own if it may be killed. */
void prepareSpawn(const ChildProcessOptions& o, const Streams& streams, bool killable,
                  SpawnSetup& setup) {
    posix_spawn_file_actions_adddup2(&setup.actions, streams.input.get(), 0);
    if (streams.output.get() >= 0) {
        posix_spawn_file_actions_adddup2(&setup.actions, streams.output.get(), 1);
        posix_spawn_file_actions_adddup2(&setup.actions, streams.output.get(), 2);
    }
    if (!o.workingDirectory.empty())
        posix_spawn_file_actions_addchdir_np(&setup.actions, o.workingDirectory.c_str());
    short flags = POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF;
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGPIPE);
    posix_spawnattr_setsigmask(&setup.attributes, &none);
    posix_spawnattr_setsigdefault(&setup.attributes, &defaults);
    if (killable) {
        flags |= POSIX_SPAWN_SETPGROUP;
        posix_spawnattr_setpgroup(&setup.attributes, 0);
    }
    posix_spawnattr_setflags(&setup.attributes, flags);
}

/** Waits for a killable child, polling (2 ms at first, at most 50 ms: short
 * runs end quickly, long ones cost nothing); kills its process group on the
 * timeout or a stop request. Sets r.ending and r.message for those, else
 * status; false (errno set) if waitpid fails. */
bool waitPolling(pid_t pid, const ChildProcessOptions& o, const std::string& commandLine,
                 const Clock::time_point& start, int& status, ChildProcessResult& r) {
    auto sleep = std::chrono::milliseconds(2);
    for (;;) {
        const pid_t w = ::waitpid(pid, &status, WNOHANG);
        if (w == pid) return true;
        if (w < 0 && errno != EINTR) return false;
        const bool late = o.timeout_s > 0 &&
                          std::chrono::duration<double>(Clock::now() - start).count() > o.timeout_s;
        if (late || o.control.stopRequested()) {
            ::kill(-pid, SIGKILL);
            waitBlocking(pid, status);
            r.ending =
                late ? ChildProcessResult::Ending::TimedOut : ChildProcessResult::Ending::Stopped;
            r.message = commandLine + ": " +
                        (late ? "exceeded the timeout of " + internal::formatNumber(o.timeout_s) +
                                    " s and was killed"
                              : "stopped (" + o.control.stopReason() + ") and killed");
            return true;
        }
        std::this_thread::sleep_for(sleep);
        sleep = std::min(sleep * 2, std::chrono::milliseconds(50));
    }
}

/** r.ending, the code or signal and the message of a wait status. */
void describeStatus(int status, const std::string& commandLine, ChildProcessResult& r) {
    if (WIFEXITED(status)) {
        r.ending = ChildProcessResult::Ending::Exited;
        r.exitCode = WEXITSTATUS(status);
        r.message = commandLine + ": exited with code " + std::to_string(r.exitCode);
        return;
    }
    r.ending = ChildProcessResult::Ending::KilledBySignal;
    r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    const char* name = ::sigdescr_np(r.signal);
    r.message = commandLine + ": killed by signal " + std::to_string(r.signal) +
                (name ? std::string(" (") + name + ")" : std::string());
}

}  // namespace

std::string findProgram(const std::string& name) {
    if (name.empty()) return std::string();
    if (name.find('/') != std::string::npos) return isExecutableFile(name) ? name : std::string();
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "/usr/bin:/bin");
    for (std::string d; std::getline(dirs, d, ':');) {
        if (d.empty()) d = ".";
        const std::string candidate = d + "/" + name;
        if (isExecutableFile(candidate)) return candidate;
    }
    return std::string();
}

std::string formatCommandLine(const std::string& program,
                              const std::vector<std::string>& arguments) {
    std::string s = quoteArgument(program);
    for (const std::string& a : arguments) s += " " + quoteArgument(a);
    return s;
}

ChildProcessResult runChildProcess(const ChildProcessOptions& o) {
    checkOptions(o);
    const std::string commandLine = formatCommandLine(o.program, o.arguments);
    std::string path = o.program;
    if (path.find('/') == std::string::npos) {
        path = findProgram(o.program);
        if (path.empty()) return notStarted(commandLine, ENOENT, "not found on PATH");
    } else if (!o.workingDirectory.empty()) {
        // The child resolves a relative path after changing its directory.
        path = std::filesystem::absolute(path).string();
    }
    if (!o.workingDirectory.empty()) {
        struct stat st;
        const int err = ::stat(o.workingDirectory.c_str(), &st) != 0 ? errno
                        : !S_ISDIR(st.st_mode)                       ? ENOTDIR
                                                                     : 0;
        if (err != 0)
            return notStarted(commandLine, err,
                              "cannot run in the working directory '" + o.workingDirectory +
                                  "': " + std::strerror(err));
    }
    Streams streams;
    const std::string streamError = streams.open(o);
    if (!streamError.empty()) return notStarted(commandLine, streams.error, streamError);
    const bool killable = o.timeout_s > 0 || o.control.stopFlag != nullptr;
    SpawnSetup setup;
    prepareSpawn(o, streams, killable, setup);

    std::vector<std::string> argStrings;
    argStrings.reserve(o.arguments.size() + 1);
    argStrings.push_back(o.program);
    argStrings.insert(argStrings.end(), o.arguments.begin(), o.arguments.end());
    std::vector<char*> argv;
    for (std::string& a : argStrings) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> envStrings;
    std::vector<char*> envp;
    if (!o.environment.empty()) {
        envStrings = mergedEnvironment(o.environment);
        for (std::string& e : envStrings) envp.push_back(e.data());
        envp.push_back(nullptr);
    }

    const Clock::time_point start = Clock::now();
    pid_t pid = 0;
    const int rc = ::posix_spawn(&pid, path.c_str(), &setup.actions, &setup.attributes, argv.data(),
                                 envp.empty() ? environ : envp.data());
    if (rc != 0)
        return notStarted(commandLine, rc, std::string("cannot be started: ") + std::strerror(rc));

    ChildProcessResult r;
    int status = 0;
    const bool waited =
        killable ? waitPolling(pid, o, commandLine, start, status, r) : waitBlocking(pid, status);
    const int waitError = errno;
    r.wallTime_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (o.captureOutput) r.output = readWholeFile(streams.output.get());
    if (!waited) {
        r.ending = ChildProcessResult::Ending::NotStarted;
        r.errorNumber = waitError;
        r.message = commandLine + ": cannot be waited for: " + std::strerror(waitError);
    } else if (r.message.empty()) {  // not timed out or stopped
        describeStatus(status, commandLine, r);
    }
    return r;
}

}  // namespace flexfold
