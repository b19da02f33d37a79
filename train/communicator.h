// communicator.h: the collectives a data-parallel training run needs, on torch's c10d engine
// (internal to train/; includes torch).
//
// World size 1 is the plain single-process run: every call is a no-op (sums of one), so the trainer
// has one code path. Otherwise the ranks meet at a c10d TCPStore (served by rank 0, or by the
// --nproc launcher) and talk through ProcessGroupGloo. Every collective waits at most the options'
// timeout; a peer that died or stopped answering turns into a DistributedError naming this rank and
// the operation, never a hang. Rendezvous problems a user can fix (an address no rank 0 answers at,
// a port in use) are InputErrors naming the option.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "train/distributed.h"

namespace tv {

// A collective failed: a rank died, was killed, or did not answer within the timeout.
class DistributedError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Communicator {
public:
    explicit Communicator(const DistributedOptions& options);
    ~Communicator();
    Communicator(const Communicator&) = delete;
    Communicator& operator=(const Communicator&) = delete;

    int rank() const { return options_.rank; }
    int world_size() const { return options_.world_size; }
    bool is_writer() const { return options_.rank == 0; }

    // In place: every tensor becomes the sum of that tensor over all ranks. The tensors are packed
    // into buckets of at most 25 MB (one all-reduce each, all in flight at once) and unpacked.
    void all_reduce_sum(const std::vector<torch::Tensor>& tensors, const char* what);
    // In place: every rank's tensors become rank 0's.
    void broadcast_from_writer(const std::vector<torch::Tensor>& tensors, const char* what);

    // Small blobs through the rendezvous store: rank 0 publishes, the others wait for and read them.
    void publish(const std::string& key, const std::string& bytes);
    std::string fetch(const std::string& key);

    // Bytes and seconds spent in all_reduce_sum so far (for the benchmark).
    double reduced_bytes() const { return reduced_bytes_; }
    double reduce_seconds() const { return reduce_seconds_; }

private:
    struct Engine;
    DistributedOptions options_;
    std::unique_ptr<Engine> engine_;
    double reduced_bytes_ = 0, reduce_seconds_ = 0;
};

}  // namespace tv
