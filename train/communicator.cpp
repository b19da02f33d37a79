// communicator.cpp: the c10d TCPStore rendezvous and the ProcessGroupGloo collectives (see
// communicator.h). The one translation unit that includes Gloo (USE_C10D_GLOO is set for it alone).
#include "train/communicator.h"

#include <csignal>

#include <chrono>
#include <cstdlib>

#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include "motion/error.h"

namespace tv {
namespace {

using Clock = std::chrono::steady_clock;

// DDP's default bucket size: big enough that the per-call latency does not matter, small enough
// that no single buffer doubles the memory of a large model's gradients.
constexpr int64_t kBucketBytes = 25 << 20;

std::chrono::milliseconds to_millis(double seconds) {
    return std::chrono::milliseconds(static_cast<long long>(seconds * 1000.0));
}

bool is_loopback(const std::string& host) {
    return host == "127.0.0.1" || host == "localhost" || host == "::1";
}

std::string where(const DistributedOptions& o) { return o.master_addr + ":" + std::to_string(o.master_port); }

// Connects to (or, for rank 0 without a launcher, serves) the rendezvous store.
c10::intrusive_ptr<c10d::Store> open_store(const DistributedOptions& o) {
    c10d::TCPStoreOptions so;
    so.port = static_cast<std::uint16_t>(o.master_port);
    so.isServer = o.rank == 0 && !o.store_served_by_launcher;
    so.waitWorkers = false;  // the process group's own rendezvous waits for every rank
    so.timeout = to_millis(o.timeout_seconds);
    try {
        return c10::make_intrusive<c10d::TCPStore>(o.master_addr, so);
    } catch (const std::exception& e) {
        if (so.isServer)
            throw InputError("--master / MASTER_PORT: rank 0 cannot serve the rendezvous at " + where(o) +
                             " (port in use or address not on this machine?): " + e.what());
        throw InputError("--master / MASTER_ADDR, MASTER_PORT: no rendezvous answered at " + where(o) + " within " +
                         std::to_string(static_cast<int>(o.timeout_seconds)) + " s: " + e.what());
    }
}

std::shared_ptr<::gloo::transport::Device> make_device(const DistributedOptions& o) {
    if (const char* ifname = std::getenv("GLOO_SOCKET_IFNAME"); ifname && *ifname)
        return c10d::ProcessGroupGloo::createDeviceForInterface(ifname);
    if (is_loopback(o.master_addr)) return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
    return c10d::ProcessGroupGloo::createDefaultDevice();
}

}  // namespace

struct Communicator::Engine {
    c10::intrusive_ptr<c10d::Store> store;
    c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

Communicator::Communicator(const DistributedOptions& options) : options_(options) {
    if (!options_.enabled()) return;
    check_distributed_options(options_);
    // A send to a rank that died raises SIGPIPE, which would end this rank silently (exit 141)
    // before Gloo reports the failed collective; ignored, the send fails and the run stops with
    // the message that names the collective and the checkpoint to resume from.
    std::signal(SIGPIPE, SIG_IGN);
    engine_ = std::make_unique<Engine>();
    engine_->store = open_store(options_);
    auto pg_options = c10d::ProcessGroupGloo::Options::create(to_millis(options_.timeout_seconds));
    pg_options->devices.push_back(make_device(options_));
    pg_options->threads = 1;  // the cores belong to the ranks' torch threads
    try {
        engine_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(engine_->store, options_.rank,
                                                                     options_.world_size, pg_options);
    } catch (const std::exception& e) {
        throw InputError("--world-size / WORLD_SIZE: rank " + std::to_string(options_.rank) + " did not meet all " +
                         std::to_string(options_.world_size) + " ranks at " + where(options_) + " within " +
                         std::to_string(static_cast<int>(options_.timeout_seconds)) + " s: " + e.what());
    }
}

Communicator::~Communicator() = default;

void Communicator::all_reduce_sum(const std::vector<torch::Tensor>& tensors, const char* what) {
    if (!options_.enabled() || tensors.empty()) return;
    const auto t0 = Clock::now();
    // Buckets of consecutive tensors of one dtype, each packed into one flat buffer (a float64
    // tensor among float32 gradients would otherwise promote the whole bucket and double its bytes).
    std::vector<std::pair<size_t, size_t>> ranges;  // [first, last) tensor of each bucket
    for (size_t i = 0; i < tensors.size();) {
        size_t j = i;
        int64_t bytes = 0;
        while (j < tensors.size() && (j == i || (bytes + static_cast<int64_t>(tensors[j].nbytes()) <= kBucketBytes &&
                                                 tensors[j].scalar_type() == tensors[i].scalar_type())))
            bytes += static_cast<int64_t>(tensors[j++].nbytes());
        ranges.emplace_back(i, j);
        i = j;
    }
    std::vector<torch::Tensor> flats;
    std::vector<c10::intrusive_ptr<c10d::Work>> works;
    try {
        for (const auto& [first, last] : ranges) {
            std::vector<torch::Tensor> parts;
            for (size_t k = first; k < last; ++k) parts.push_back(tensors[k].reshape({-1}));
            flats.push_back(torch::cat(parts));
            std::vector<torch::Tensor> one{flats.back()};
            works.push_back(engine_->group->allreduce(one));
            reduced_bytes_ += static_cast<double>(flats.back().nbytes());
        }
        for (auto& w : works) w->wait(to_millis(options_.timeout_seconds));
    } catch (const std::exception& e) {
        throw DistributedError("rank " + std::to_string(options_.rank) + ": " + what +
                               " failed (a rank died, was stopped, or did not answer within " +
                               std::to_string(static_cast<int>(options_.timeout_seconds)) + " s): " + e.what());
    }
    torch::NoGradGuard no_grad;
    for (size_t b = 0; b < ranges.size(); ++b) {
        int64_t offset = 0;
        for (size_t k = ranges[b].first; k < ranges[b].second; ++k) {
            const int64_t n = tensors[k].numel();
            tensors[k].copy_(flats[b].slice(0, offset, offset + n).view(tensors[k].sizes()));
            offset += n;
        }
    }
    reduce_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
}

void Communicator::broadcast_from_writer(const std::vector<torch::Tensor>& tensors, const char* what) {
    if (!options_.enabled() || tensors.empty()) return;
    torch::NoGradGuard no_grad;
    try {
        for (const auto& t : tensors) {
            std::vector<torch::Tensor> one{t};  // parameters are contiguous: in place
            engine_->group->broadcast(one)->wait(to_millis(options_.timeout_seconds));
        }
    } catch (const std::exception& e) {
        throw DistributedError("rank " + std::to_string(options_.rank) + ": " + what + " failed: " + e.what());
    }
}

void Communicator::publish(const std::string& key, const std::string& bytes) {
    if (!options_.enabled()) return;
    engine_->store->set(key, std::vector<uint8_t>(bytes.begin(), bytes.end()));
}

std::string Communicator::fetch(const std::string& key) {
    if (!options_.enabled()) return {};
    try {
        const std::vector<uint8_t> v = engine_->store->get(key);
        return std::string(v.begin(), v.end());
    } catch (const std::exception& e) {
        throw DistributedError("rank " + std::to_string(options_.rank) + ": waiting for '" + key +
                               "' from rank 0 failed: " + e.what());
    }
}

}  // namespace tv
