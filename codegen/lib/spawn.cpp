// spawn.cpp: see spawn.hpp.
#include "spawn.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace hc {

namespace {
[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("codegen/lib/spawn.cpp: " + what); }

// posix_spawn_file_actions_t with its destroy on every exit path.
struct FileActions {
    posix_spawn_file_actions_t fa;
    FileActions() {
        if (posix_spawn_file_actions_init(&fa) != 0) fail("posix_spawn_file_actions_init failed");
    }
    ~FileActions() { posix_spawn_file_actions_destroy(&fa); }
    FileActions(const FileActions&) = delete;
    FileActions& operator=(const FileActions&) = delete;
};
}  // namespace

int run_process(const std::vector<std::string>& argv, const std::string& cwd, const std::string& out,
                const std::string& err) {
    if (argv.empty() || argv[0].empty()) fail("run_process: empty argv");
    std::vector<char*> av;
    for (const std::string& a : argv) av.push_back(const_cast<char*>(a.c_str()));
    av.push_back(nullptr);
    FileActions f;
    const int wr = O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC;
    if (!cwd.empty() && posix_spawn_file_actions_addchdir_np(&f.fa, cwd.c_str()) != 0)
        fail("run_process: addchdir failed");
    // the output files are opened after the chdir: relative names are relative to cwd
    if (posix_spawn_file_actions_addopen(&f.fa, 0, "/dev/null", O_RDONLY, 0) != 0 ||
        posix_spawn_file_actions_addopen(&f.fa, 1, out.empty() ? "/dev/null" : out.c_str(), wr, 0644) != 0 ||
        posix_spawn_file_actions_addopen(&f.fa, 2, err.empty() ? "/dev/null" : err.c_str(), wr, 0644) != 0)
        fail("run_process: addopen failed");
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, av[0], &f.fa, nullptr, av.data(), environ);
    if (rc != 0) fail("cannot start " + printable(argv[0]) + ": " + std::strerror(rc));
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) fail("waitpid failed for " + printable(argv[0]) + ": " + std::strerror(errno));
    if (WIFSIGNALED(status)) fail(printable(argv[0]) + " killed by signal " + std::to_string(WTERMSIG(status)));
    return WIFEXITED(status) ? WEXITSTATUS(status) : 255;
}

std::string printable(const std::string& text) {
    std::string s = text;
    for (char& c : s) {
        const unsigned char u = static_cast<unsigned char>(c);
        if (u < 0x20 || u > 0x7e || std::strchr("*\\\"'<>", c)) c = '_';
    }
    return s;
}

}  // namespace hc
