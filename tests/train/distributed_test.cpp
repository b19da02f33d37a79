// Data-parallel training on 127.0.0.1 (train/distributed.h, train/communicator.h): real ranks of
// the temos-viz binary, launched with --nproc or with the torchrun variables.
//
// - Equivalence: 2 ranks x 2 clips per step end with the same weights as 1 rank x 4 clips per step
//   (same seed, same data order): every rank draws the whole global batch's choices and latent noise
//   and the losses are normalised by the global batch, so only float32 round-off differs. Dropout is
//   off for this test: its masks are drawn per rank, a different (equally valid) random stream.
// - Faults: a rank killed mid-run makes the other exit non-zero within the collective timeout,
//   naming the failure and the checkpoint, which then resumes with one rank; a wrong rendezvous
//   address, a port in use and options that differ between ranks exit 2 naming the option.
//
// Needs the Bandai data and the GloVe package (scripts/prepare-data.sh); skips with a message otherwise.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "model/glove.h"
#include "model/safetensors.h"
#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

using Clock = std::chrono::steady_clock;

const char* const kClips =
    "dataset-1_walk_normal_001,dataset-1_walk_happy_001,dataset-1_kick_normal_001,dataset-1_bow_normal_001,"
    "dataset-1_run_normal_001,dataset-1_walk_angry_001,dataset-1_bow_sad_001,dataset-1_walk_sad_001";

// A small model on eight real clips; `extra` adds or overrides flags.
std::string train_command(const std::string& data, const std::string& dir, const std::string& out,
                          const std::string& extra) {
    return std::string(TEMOS_VIZ_BINARY) + " train --data " + data + " --cache " + dir + "/cache.bin --glove " +
           default_glove_json_path() + " --out " + dir + "/" + out + " --only-clips " + kClips +
           " --layers 1 --latent 32 --ff 64 --heads 4 --vocab 2000 --float32 --crop 40 --word-dropout 0.1"
           " --mirror 0.5 --threads 1 " +
           extra;
}

// Starts `command` through the shell (exec'd, so the pid is the program's) with extra variables.
pid_t spawn(const std::string& command, const std::string& variables, const std::string& log) {
    const std::string line = "exec env " + variables + " " + command + " > " + log + " 2>&1";
    const pid_t pid = fork();
    if (pid == 0) {
        execl("/bin/sh", "sh", "-c", line.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    return pid;
}

// The exit code of `pid` (128 + signal when killed), or -1 if it is still running after `seconds`.
int wait_for(pid_t pid, double seconds) {
    const auto t0 = Clock::now();
    while (std::chrono::duration<double>(Clock::now() - t0).count() < seconds) {
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid)
            return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : WEXITSTATUS(status);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return -1;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A TCP socket bound to `address` on a free port (its number in *port), listening when asked.
int bound_socket(uint32_t address, bool listening, int* port) {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(address);
    if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return -1;
    if (listening) listen(fd, 1);
    socklen_t n = sizeof a;
    getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
    *port = ntohs(a.sin_port);
    return fd;
}

// A TCP port nobody listens on now (bound and released).
int free_port() {
    int port = 0;
    close(bound_socket(INADDR_LOOPBACK, false, &port));
    return port;
}

std::string rank_variables(int rank, int port) {
    return "WORLD_SIZE=2 RANK=" + std::to_string(rank) + " LOCAL_RANK=" + std::to_string(rank) +
           " MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(port);
}

class Distributed : public ::testing::Test {
protected:
    void SetUp() override {
        const std::string one = test::bandai_data_dir(1);
        if (one.empty() || default_glove_json_path().empty())
            GTEST_SKIP() << "skipped: needs Bandai Namco dataset 1 and the GloVe package (scripts/prepare-data.sh)";
        data = fs::path(one).parent_path().string();
        dir = test::make_temp_dir("distributed");
    }
    std::string data, dir;
};

TEST_F(Distributed, TwoRanksGiveTheWeightsOfOneRankWithTheGlobalBatch) {
    std::string log;
    // 3 epochs of 8 clips: 6 optimiser steps of 4 clips.
    ASSERT_EQ(test::run_command(train_command(data, dir, "one", "--dropout 0 --epochs 3 --batch 4"), &log), 0) << log;
    ASSERT_EQ(test::run_command(train_command(data, dir, "two", "--dropout 0 --epochs 3 --batch 2 --nproc 2"), &log), 0)
        << log;
    EXPECT_NE(log.find("x 2 ranks"), std::string::npos) << log;
    // The control: the same run stopped one epoch (two steps) earlier.
    ASSERT_EQ(test::run_command(train_command(data, dir, "shorter", "--dropout 0 --epochs 2 --batch 4"), &log), 0) << log;
    const SafeTensors one = SafeTensors::load(dir + "/one/weights.safetensors");
    const SafeTensors two = SafeTensors::load(dir + "/two/weights.safetensors");
    const SafeTensors other = SafeTensors::load(dir + "/shorter/weights.safetensors");
    double worst = 0, worst_other = 0;
    for (const TensorInfo& t : one.tensors()) {
        const std::string& name = t.name;
        const std::vector<float> a = one.to_float32(t), b = two.to_float32(two.at(name)),
                                 c = other.to_float32(other.at(name));
        ASSERT_EQ(a.size(), b.size()) << name;
        for (size_t i = 0; i < a.size(); ++i) {
            worst = std::max(worst, static_cast<double>(std::fabs(a[i] - b[i])));
            worst_other = std::max(worst_other, static_cast<double>(std::fabs(a[i] - c[i])));
        }
    }
    std::printf("largest weight difference after 6 steps: 1 rank vs 2 ranks %.2g; 6 steps vs 4 steps %.2g\n", worst,
                worst_other);
    // Measured 2e-6: float32 round-off (other summation orders). An AdamW step at lr 1e-4 moves a
    // weight by up to about 1e-4, so one step more or less, or a step on other clips, is far outside.
    EXPECT_LT(worst, 2e-5);
    EXPECT_GT(worst_other, 5e-5);
}

TEST_F(Distributed, AKilledRankStopsTheOtherAndTheCheckpointResumesOnOneRank) {
    std::string log;
    ASSERT_EQ(test::run_command(train_command(data, dir, "run", "--epochs 3 --batch 2 --nproc 2"), &log), 0) << log;
    ASSERT_TRUE(fs::is_regular_file(dir + "/run/checkpoint/state.json"));

    // Resume on two ranks started the torchrun way, then kill rank 1 mid-run.
    const int port = free_port();
    const std::string resume = train_command(data, dir, "run", "--resume --epochs 100000 --batch 2 --timeout 20");
    const pid_t r0 = spawn(resume, rank_variables(0, port), dir + "/rank0.log");
    const pid_t r1 = spawn(resume, rank_variables(1, port), dir + "/rank1.log");
    const auto t0 = Clock::now();
    while (read_text(dir + "/rank0.log").find("epoch 8 done") == std::string::npos &&
           std::chrono::duration<double>(Clock::now() - t0).count() < 120)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_NE(read_text(dir + "/rank0.log").find("epoch 8 done"), std::string::npos) << read_text(dir + "/rank0.log");
    kill(r1, SIGKILL);
    const auto killed = Clock::now();
    const int code = wait_for(r0, 30);
    const double seconds = std::chrono::duration<double>(Clock::now() - killed).count();
    wait_for(r1, 5);
    if (code == -1) kill(r0, SIGKILL);
    const std::string rank0 = read_text(dir + "/rank0.log");
    std::printf("rank 0 exited %.1f s after rank 1 was killed, code %d\n", seconds, code);
    ASSERT_NE(code, -1) << "rank 0 still running 30 s after rank 1 was killed (--timeout 20)";
    EXPECT_NE(code, 0);
    EXPECT_NE(rank0.find("failed"), std::string::npos) << rank0;
    EXPECT_NE(rank0.find("continue with --resume"), std::string::npos) << rank0;

    // The checkpoint on disk, written by 2 ranks, resumes with 1 (same global batch).
    ASSERT_EQ(test::run_command(train_command(data, dir, "run", "--resume --epochs 4 --batch 4"), &log), 0) << log;
    EXPECT_NE(log.find("written by 2 ranks"), std::string::npos) << log;
    EXPECT_NE(log.find("epoch 4 done"), std::string::npos) << log;
}

TEST_F(Distributed, RendezvousAndOptionMistakesExitWithTwoNamingTheOption) {
    std::string log;
    // No rank 0 at that address: rank 1 gives up after its timeout.
    const std::string lone = train_command(data, dir, "lone", "--epochs 1 --timeout 3");
    EXPECT_EQ(test::run_command("env " + rank_variables(1, free_port()) + " " + lone, &log), 2) << log;
    EXPECT_NE(log.find("--master"), std::string::npos) << log;

    // The port is taken: rank 0 cannot serve the rendezvous.
    int taken = 0;
    const int fd = bound_socket(INADDR_ANY, true, &taken);
    ASSERT_GE(fd, 0);
    EXPECT_EQ(test::run_command("env " + rank_variables(0, taken) + " " + lone, &log), 2) << log;
    EXPECT_NE(log.find("--master / MASTER_PORT"), std::string::npos) << log;
    close(fd);

    // The ranks disagree on the batch: both stop, naming --batch.
    const int port = free_port();
    const pid_t r0 = spawn(train_command(data, dir, "mismatch", "--epochs 1 --batch 2 --timeout 30"),
                           rank_variables(0, port), dir + "/m0.log");
    const pid_t r1 = spawn(train_command(data, dir, "mismatch", "--epochs 1 --batch 3 --timeout 30"),
                           rank_variables(1, port), dir + "/m1.log");
    EXPECT_EQ(wait_for(r0, 60), 2) << read_text(dir + "/m0.log");
    EXPECT_EQ(wait_for(r1, 60), 2) << read_text(dir + "/m1.log");
    EXPECT_NE(read_text(dir + "/m0.log").find("--batch: rank 1 has 3, rank 0 has 2"), std::string::npos)
        << read_text(dir + "/m0.log");
    EXPECT_FALSE(fs::exists(dir + "/mismatch/weights.safetensors"));

    // --nproc and a world size from the variables are two launchers at once.
    EXPECT_EQ(test::run_command("env WORLD_SIZE=2 " + train_command(data, dir, "both", "--nproc 2"), &log), 2) << log;
    EXPECT_NE(log.find("--nproc"), std::string::npos) << log;
}

}  // namespace
}  // namespace tv
