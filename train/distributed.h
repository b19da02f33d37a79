// distributed.h: where a training process stands in a data-parallel run, and the launcher of local
// ranks (torch-free).
//
// A run of W processes ("ranks") trains one model: every rank holds the whole model, takes its
// share of each global batch, and the ranks sum their gradients before each optimiser step
// (train/communicator.h, on torch's c10d engine: a TCPStore for the rendezvous, ProcessGroupGloo for
// the collectives). The launch conventions are the PyTorch ecosystem's, so torchrun-style and
// srun-style launchers work unchanged:
//   MASTER_ADDR, MASTER_PORT  where rank 0 (or the launcher) serves the rendezvous store
//   WORLD_SIZE, RANK          the number of ranks and this one's number (0 = the one that writes)
//   LOCAL_RANK                this rank's number on its machine
//   TORCHELASTIC_USE_AGENT_STORE=True  the launcher serves the store, rank 0 only connects to it
// or the flags --world-size/--rank/--master HOST:PORT, which win over the variables. `--nproc N`
// starts N local ranks itself (run_local_ranks): the easy way to use every core of one machine.
#pragma once

#include <string>
#include <vector>

namespace tv {

struct DistributedOptions {
    int world_size = 1;
    int rank = 0;
    int local_rank = 0;
    std::string master_addr = "127.0.0.1";
    int master_port = 29500;
    // Every collective (and the rendezvous) fails after this long without an answer from all
    // ranks, so that a dead or stuck rank stops the others instead of hanging them.
    double timeout_seconds = 300;
    bool store_served_by_launcher = false;  // TORCHELASTIC_USE_AGENT_STORE
    bool enabled() const { return world_size > 1; }
};

// The options from the environment variables above (world size 1 when WORLD_SIZE is unset).
// InputError naming the variable for a value that is not a number in range.
DistributedOptions distributed_options_from_environment();

// "HOST:PORT" into the options; InputError naming `flag` when malformed.
void parse_master_address(const std::string& text, const std::string& flag, DistributedOptions& options);

// Checks world size, rank and port; InputError naming the flag or variable.
void check_distributed_options(const DistributedOptions& options);

// --nproc N: serves the rendezvous store on 127.0.0.1 (a free port), starts N copies of this
// program with `args` (the command line without --nproc) and the variables above set, and waits.
// When one rank fails, the others are stopped and its exit code is returned; 0 when all succeed.
int run_local_ranks(int nproc, const std::vector<std::string>& args, double timeout_seconds);

}  // namespace tv
