// distributed.cpp: the launch variables and flags, and the --nproc launcher (see distributed.h).
#include "train/distributed.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "motion/error.h"

namespace tv {
namespace {

// An integer environment variable in [lo, hi]; `fallback` when unset or empty.
long long integer_variable(const char* name, long long fallback, long long lo, long long hi) {
    const char* v = std::getenv(name);
    if (!v || !*v) return fallback;
    char* end = nullptr;
    const long long x = std::strtoll(v, &end, 10);
    if (*end != '\0' || x < lo || x > hi)
        throw InputError(std::string(name) + ": expected an integer in " + std::to_string(lo) + ".." +
                         std::to_string(hi) + ", got '" + v + "'");
    return x;
}

// The launcher's children, for the signal handler that passes a SIGTERM or SIGINT on.
constexpr int kMaxLocalRanks = 256;
pid_t g_children[kMaxLocalRanks];
volatile sig_atomic_t g_child_count = 0;

void forward_signal(int sig) {
    for (int i = 0; i < g_child_count; ++i)
        if (g_children[i] > 0) kill(g_children[i], sig);
}

std::string describe_status(int status) {
    if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
    return "exited with code " + std::to_string(WEXITSTATUS(status));
}

int exit_code_of(int status) { return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status); }

}  // namespace

DistributedOptions distributed_options_from_environment() {
    DistributedOptions o;
    o.world_size = static_cast<int>(integer_variable("WORLD_SIZE", 1, 1, 65536));
    o.rank = static_cast<int>(integer_variable("RANK", 0, 0, 65535));
    o.local_rank = static_cast<int>(integer_variable("LOCAL_RANK", 0, 0, 65535));
    o.master_port = static_cast<int>(integer_variable("MASTER_PORT", 29500, 1, 65535));
    if (const char* a = std::getenv("MASTER_ADDR"); a && *a) o.master_addr = a;
    if (const char* s = std::getenv("TORCHELASTIC_USE_AGENT_STORE"); s && std::strcmp(s, "True") == 0)
        o.store_served_by_launcher = true;
    return o;
}

void parse_master_address(const std::string& text, const std::string& flag, DistributedOptions& o) {
    const size_t colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
        throw InputError(flag + ": expected HOST:PORT, got '" + text + "'");
    const std::string port = text.substr(colon + 1);
    char* end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (*end != '\0' || p < 1 || p > 65535) throw InputError(flag + ": expected a port in 1..65535, got '" + port + "'");
    o.master_addr = text.substr(0, colon);
    o.master_port = static_cast<int>(p);
}

void check_distributed_options(const DistributedOptions& o) {
    if (o.world_size < 1) throw InputError("--world-size / WORLD_SIZE: expected at least 1");
    if (o.rank < 0 || o.rank >= o.world_size)
        throw InputError("--rank / RANK: expected 0.." + std::to_string(o.world_size - 1) + " for world size " +
                         std::to_string(o.world_size) + ", got " + std::to_string(o.rank));
    if (o.master_port < 1 || o.master_port > 65535) throw InputError("--master / MASTER_PORT: expected 1..65535");
    if (!(o.timeout_seconds > 0)) throw InputError("--timeout: expected > 0 seconds");
}

int run_local_ranks(int nproc, const std::vector<std::string>& args, double timeout_seconds) {
    if (nproc < 1 || nproc > kMaxLocalRanks) throw InputError("--nproc: expected 1..256");
    // The store outlives every rank, as torchrun's agent store does; the ranks only connect to it.
    c10d::TCPStoreOptions so;
    so.port = 0;  // any free port
    so.isServer = true;
    so.waitWorkers = false;
    so.timeout = std::chrono::milliseconds(static_cast<long long>(timeout_seconds * 1000));
    auto store = c10::make_intrusive<c10d::TCPStore>("127.0.0.1", so);
    const std::string port = std::to_string(store->getPort());

    std::vector<std::string> argv_text = {"temos-viz"};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);

    struct sigaction forward{};
    forward.sa_handler = forward_signal;
    sigemptyset(&forward.sa_mask);
    sigaction(SIGTERM, &forward, nullptr);
    sigaction(SIGINT, &forward, nullptr);
    for (int r = 0; r < nproc; ++r) {
        const pid_t pid = fork();
        if (pid < 0) throw std::runtime_error(std::string("--nproc: fork failed: ") + std::strerror(errno));
        if (pid == 0) {
            signal(SIGTERM, SIG_DFL);
            signal(SIGINT, SIG_DFL);
            setenv("MASTER_ADDR", "127.0.0.1", 1);
            setenv("MASTER_PORT", port.c_str(), 1);
            setenv("WORLD_SIZE", std::to_string(nproc).c_str(), 1);
            setenv("RANK", std::to_string(r).c_str(), 1);
            setenv("LOCAL_RANK", std::to_string(r).c_str(), 1);
            setenv("LOCAL_WORLD_SIZE", std::to_string(nproc).c_str(), 1);
            setenv("TORCHELASTIC_USE_AGENT_STORE", "True", 1);
            setenv("GLOG_minloglevel", "3", 0);  // c10d's own log lines repeat what our messages say
            execv("/proc/self/exe", argv.data());
            std::fprintf(stderr, "--nproc: cannot start rank %d: %s\n", r, std::strerror(errno));
            _exit(127);
        }
        g_children[r] = pid;
        g_child_count = r + 1;
    }
    int first_failure = 0;
    for (int alive = nproc; alive > 0;) {
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            break;
        }
        --alive;
        int rank = 0;
        while (rank < nproc && g_children[rank] != pid) ++rank;
        if (rank < nproc) g_children[rank] = 0;
        if (exit_code_of(status) != 0 && first_failure == 0) {
            first_failure = exit_code_of(status);
            std::fprintf(stderr, "--nproc: rank %d %s; stopping the other ranks\n", rank, describe_status(status).c_str());
            forward_signal(SIGTERM);
        }
    }
    g_child_count = 0;
    signal(SIGTERM, SIG_DFL);
    signal(SIGINT, SIG_DFL);
    return first_failure;
}

}  // namespace tv
