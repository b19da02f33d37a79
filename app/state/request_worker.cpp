// request_worker.cpp: see request_worker.h.
#include "app/state/request_worker.h"

#include <chrono>
#include <exception>

namespace tv {

namespace {
double now_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

bool JobContext::superseded() const { return worker_ && worker_->is_superseded(id_, lane_); }

void JobContext::set_progress(float fraction, const std::string& status) const {
    if (!worker_) return;
    std::lock_guard<std::mutex> lock(worker_->mutex_);
    if (worker_->current_.busy && worker_->running_) {
        worker_->current_.progress = fraction;
        worker_->current_.status = status;
    }
}

RequestWorker::RequestWorker() : thread_([this] { run(); }) {}

RequestWorker::~RequestWorker() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        queue_.clear();
    }
    cv_.notify_all();
    thread_.join();
}

bool lane_supersedes(Lane lane) { return lane != Lane::kImport && lane != Lane::kExport; }

std::uint64_t RequestWorker::submit(Lane lane, const std::string& label, JobFn job) {
    std::uint64_t id;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        id = next_id_++;
        if (!lane_supersedes(lane)) {
            queue_.push_back(Job{id, lane, label, std::move(job)});
            cv_.notify_all();
            return id;
        }
        bool found = false;
        for (auto& [l, newest] : latest_)
            if (l == lane) {
                newest = id;
                found = true;
            }
        if (!found) latest_.emplace_back(lane, id);
        for (auto it = queue_.begin(); it != queue_.end();) {
            if (it->lane == lane) {
                it = queue_.erase(it);
                ++superseded_count_;
            } else {
                ++it;
            }
        }
        queue_.push_back(Job{id, lane, label, std::move(job)});
    }
    cv_.notify_all();
    return id;
}

std::vector<Completion> RequestWorker::take_completed() {
    std::vector<Completion> out;
    std::lock_guard<std::mutex> lock(mutex_);
    out.swap(done_);
    cv_.notify_all();
    return out;
}

WorkerStatus RequestWorker::status() const {
    std::lock_guard<std::mutex> lock(mutex_);
    WorkerStatus s = current_;
    s.busy = running_;
    s.queued = static_cast<int>(queue_.size());
    if (running_) s.seconds = now_seconds() - started_at_;
    return s;
}

bool RequestWorker::idle() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return !running_ && queue_.empty() && done_.empty();
}

bool RequestWorker::wait_idle(double timeout_seconds) const {
    std::unique_lock<std::mutex> lock(mutex_);
    // "Idle" here means no job left to run; completions may wait for the UI to take them.
    return cv_.wait_for(lock, std::chrono::duration<double>(timeout_seconds), [&] { return !running_ && queue_.empty(); });
}

std::uint64_t RequestWorker::latest(Lane lane) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [l, newest] : latest_)
        if (l == lane) return newest;
    return 0;
}

bool RequestWorker::is_superseded(std::uint64_t id, Lane lane) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return true;
    for (const auto& [l, newest] : latest_)
        if (l == lane) return newest != id;
    return false;
}

void RequestWorker::run() {
    for (;;) {
        Job job;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
            if (stopping_) return;
            job = std::move(queue_.front());
            queue_.pop_front();
            running_ = true;
            current_ = WorkerStatus{};
            current_.busy = true;
            current_.lane = job.lane;
            current_.label = job.label;
            started_at_ = now_seconds();
        }
        JobContext ctx;
        ctx.worker_ = this;
        ctx.id_ = job.id;
        ctx.lane_ = job.lane;
        Completion c;
        c.id = job.id;
        c.lane = job.lane;
        c.label = job.label;
        const double t0 = now_seconds();
        try {
            c.apply = job.fn(ctx);
        } catch (const std::exception& e) {
            c.error = e.what();
        } catch (...) {
            c.error = "unknown failure";
        }
        c.seconds = now_seconds() - t0;
        const bool stale = is_superseded(job.id, job.lane);
        {
            std::lock_guard<std::mutex> lock(mutex_);
            running_ = false;
            current_ = WorkerStatus{};
            if (stale) ++superseded_count_;
            else done_.push_back(std::move(c));
        }
        cv_.notify_all();
    }
}

}  // namespace tv
