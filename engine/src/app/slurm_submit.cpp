// Submitting a sharded job with sbatch (quadface/slurm.hpp; docs/cluster.md).
#include "quadface/slurm.hpp"

#include "quadface/error.hpp"
#include "quadface/video.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace quadface {
namespace {

struct Finished {
    int status = -1; ///< exit status, -1 when killed by a signal
    std::string out, err;
};

/// Runs `argv` and collects its stdout and stderr (both small: sbatch prints a job id or one
/// error).
Finished run_program(const std::vector<std::string>& argv) {
    int out[2], err[2];
    if (::pipe2(out, O_CLOEXEC) != 0) {
        throw Error(ErrorKind::Runtime, std::string("pipe: ") + std::strerror(errno));
    }
    if (::pipe2(err, O_CLOEXEC) != 0) {
        const int e = errno;
        ::close(out[0]);
        ::close(out[1]);
        throw Error(ErrorKind::Runtime, std::string("pipe: ") + std::strerror(e));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, out[1], 1);
    posix_spawn_file_actions_adddup2(&actions, err[1], 2);
    std::vector<char*> args;
    for (const auto& a : argv)
        args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    pid_t pid = -1;
    const int rc =
        ::posix_spawn(&pid, argv.front().c_str(), &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(out[1]);
    ::close(err[1]);
    Finished result;
    if (rc != 0) {
        ::close(out[0]);
        ::close(err[0]);
        throw Error(ErrorKind::Runtime, "cannot start " + argv.front() + ": " + std::strerror(rc));
    }
    pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
    std::string* sinks[2] = {&result.out, &result.err};
    int open = 2;
    while (open > 0) {
        if (::poll(fds, 2, -1) < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || fds[i].revents == 0)
                continue;
            char buffer[4096];
            const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
            if (n > 0) {
                sinks[i]->append(buffer, static_cast<std::size_t>(n));
            } else if (n == 0 || errno != EINTR) {
                ::close(fds[i].fd);
                fds[i].fd = -1;
                --open;
            }
        }
    }
    for (const auto& f : fds) {
        if (f.fd >= 0)
            ::close(f.fd);
    }
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return result;
}

/// The last non-empty line, without sbatch's "sbatch: error: " prefix.
std::string last_line(const std::string& text) {
    std::string last;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos)
            end = text.size();
        std::string line = text.substr(start, end - start);
        if (line.find_first_not_of(" \t\r") != std::string::npos)
            last = line;
        start = end + 1;
    }
    for (const char* prefix : {"sbatch: error: ", "sbatch: "}) {
        if (last.rfind(prefix, 0) == 0) {
            last = last.substr(std::strlen(prefix));
            break;
        }
    }
    return last.empty() ? "no message" : last;
}

/// "1234" or "1234;cluster" from --parsable; empty when it is not that.
std::string job_id(const std::string& out) {
    std::string id = out.substr(0, out.find_first_of(";\n"));
    const bool ok = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
    return ok ? id : std::string();
}

std::string sbatch(const std::string& program, const std::vector<std::string>& options,
                   const std::filesystem::path& script) {
    std::vector<std::string> argv{program, "--parsable"};
    argv.insert(argv.end(), options.begin(), options.end());
    argv.push_back(script.string());
    const Finished done = run_program(argv);
    const std::string id = job_id(done.out);
    if (done.status != 0 || id.empty()) {
        throw Error(ErrorKind::Runtime,
                    script.string() + ": the cluster refused the job (sbatch: " +
                        last_line(done.err.empty() ? done.out : done.err) + ")");
    }
    return id;
}

} // namespace

std::string find_sbatch() {
    const std::string program = find_on_path("sbatch");
    if (program.empty()) {
        throw_usage("sbatch is not on PATH: run where Slurm's client commands are (Debian: "
                    "slurm-client), or submit the written scripts there");
    }
    return program;
}

SlurmSubmission submit_slurm_job(const SlurmJob& job, const SlurmFiles& files) {
    const std::string program = find_sbatch();
    SlurmSubmission submitted;
    submitted.array_id = sbatch(program, {}, files.shards);
    try {
        submitted.merge_id =
            sbatch(program, {merge_dependency(job, submitted.array_id)}, files.merge);
    } catch (const Error& e) {
        // Shards without their merge job would render and never be checked: take them back.
        const std::string scancel = find_on_path("scancel");
        std::string undone = " (array job " + submitted.array_id + " is cancelled again)";
        if (scancel.empty() || run_program({scancel, submitted.array_id}).status != 0) {
            undone = " (array job " + submitted.array_id +
                     " was submitted and could not be cancelled: scancel it)";
        }
        throw Error(ErrorKind::Runtime, e.what() + undone);
    }
    return submitted;
}

} // namespace quadface
