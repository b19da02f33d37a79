// request_worker.h: the one background thread that runs model work (loading, generation, encoding,
// decoding) so the window never waits on it.
//
// Requests belong to a lane (Lane below: model loading, generation, interpolation, ...). Within a
// lane a newer request supersedes an older one: a request still queued is dropped unrun, and one
// already running is told through JobContext::superseded() (long jobs check it between steps) and
// its result is discarded. Imports and exports are the exception (lane_supersedes): every one of
// them counts, so three files dropped on the window are three imports.
// Lanes do not supersede each other, so dragging the interpolation slider never cancels a generation.
// Jobs run one at a time in submission order, since the model is not safe to call concurrently.
//
// A job returns an "apply" closure that the UI thread runs from take_completed(): all state the
// window reads is changed on the UI thread only, so panels need no locks. A job that throws delivers
// its message as an error instead (shown in the window), never a crash.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace tv {

// The kinds of request.
enum class Lane { kModel, kGenerate, kTokens, kInterpolation, kLatent, kImport, kExport };
// Whether a newer request of the lane supersedes the older ones (all but imports and exports).
bool lane_supersedes(Lane lane);

class JobContext {
public:
    // True once a newer request of the same lane arrived, or the worker is shutting down.
    bool superseded() const;
    // Progress in [0,1] and a short status ("decoding 3/8"), shown by the UI's busy indicator.
    void set_progress(float fraction, const std::string& status) const;

private:
    friend class RequestWorker;
    class RequestWorker* worker_ = nullptr;
    std::uint64_t id_ = 0;
    Lane lane_ = Lane::kModel;
};

using ApplyFn = std::function<void()>;
using JobFn = std::function<ApplyFn(const JobContext&)>;

struct Completion {
    std::uint64_t id = 0;
    Lane lane = Lane::kModel;
    std::string label;
    ApplyFn apply;          // null when the job failed
    std::string error;      // the exception's message when it failed
    double seconds = 0.0;   // time the job ran
};

struct WorkerStatus {
    bool busy = false;
    Lane lane = Lane::kModel;  // meaningful while busy
    std::string label;   // what is running ("generating 3 samples")
    std::string status;  // last set_progress text
    float progress = -1.0f;  // -1: indeterminate
    double seconds = 0.0;    // running for
    int queued = 0;
};

class RequestWorker {
public:
    RequestWorker();
    ~RequestWorker();  // stops after the running job; queued jobs are dropped
    RequestWorker(const RequestWorker&) = delete;
    RequestWorker& operator=(const RequestWorker&) = delete;

    // Queues a job; supersedes queued and running jobs of the same lane. Returns the request id.
    std::uint64_t submit(Lane lane, const std::string& label, JobFn job);

    // Finished, non-superseded jobs since the last call, oldest first. UI thread.
    std::vector<Completion> take_completed();

    WorkerStatus status() const;
    // True while a job runs or waits, or a completion has not been taken yet.
    bool idle() const;
    // Blocks until idle() or the timeout; true when idle. For scripts and tests.
    bool wait_idle(double timeout_seconds) const;
    // The newest request id of a lane (0 when none).
    std::uint64_t latest(Lane lane) const;
    int superseded_count() const { return superseded_count_.load(); }

private:
    friend class JobContext;
    struct Job {
        std::uint64_t id;
        Lane lane;
        std::string label;
        JobFn fn;
    };
    void run();
    bool is_superseded(std::uint64_t id, Lane lane) const;

    mutable std::mutex mutex_;
    mutable std::condition_variable cv_;
    std::deque<Job> queue_;
    std::vector<Completion> done_;
    std::vector<std::pair<Lane, std::uint64_t>> latest_;  // lane -> newest id
    std::uint64_t next_id_ = 1;
    bool stopping_ = false;
    bool running_ = false;
    WorkerStatus current_;
    double started_at_ = 0.0;
    std::atomic<int> superseded_count_{0};
    std::thread thread_;
};

}  // namespace tv
