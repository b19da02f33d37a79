// output_transaction.cpp: see output_transaction.h.
#include "motion/output_transaction.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "motion/error.h"

namespace tv {

namespace fs = std::filesystem;

namespace {

// Every temporary (and every folder created for outputs) of the process, for the signal handler:
// an append-only list, newest first, so files go before the folders holding them (nodes are never
// freed, so the handler can walk it at any moment); `live` says it may still exist.
struct TemporaryNode {
    std::string path;
    bool directory = false;
    std::atomic<bool> live{true};
    TemporaryNode* next = nullptr;
};
std::atomic<TemporaryNode*> g_temporaries{nullptr};
std::atomic<unsigned long> g_counter{0};

extern "C" void remove_temporaries_and_reraise(int sig) {
    for (TemporaryNode* n = g_temporaries.load(); n; n = n->next)
        if (n->live.load()) n->directory ? ::rmdir(n->path.c_str()) : ::unlink(n->path.c_str());  // async-signal-safe
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

void install_signal_handlers_once() {
    static std::once_flag once;
    std::call_once(once, [] {
        for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
            struct sigaction old{};
            ::sigaction(sig, nullptr, &old);
            if (old.sa_handler != SIG_DFL) continue;  // someone else (the window) handles it
            struct sigaction sa{};
            sa.sa_handler = remove_temporaries_and_reraise;
            sigemptyset(&sa.sa_mask);
            ::sigaction(sig, &sa, nullptr);
        }
    });
}

TemporaryNode* push_node(const std::string& path, bool directory) {
    install_signal_handlers_once();
    auto* node = new TemporaryNode;
    node->path = path;
    node->directory = directory;
    node->next = g_temporaries.load();
    while (!g_temporaries.compare_exchange_weak(node->next, node)) {
    }
    return node;
}

TemporaryNode* new_temporary(const std::string& target) {
    const fs::path dir = fs::path(target).parent_path();
    return push_node((dir / (".tv-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++) + ".tmp" +
                             fs::path(target).extension().string()))
                         .string(),
                     false);
}

void discard(TemporaryNode* node) {
    ::unlink(node->path.c_str());
    node->live = false;
}

// Writes bytes to node's temporary; on failure removes it and throws naming the target.
void write_temporary(TemporaryNode* node, const std::string& target, const std::string& bytes) {
    std::FILE* f = std::fopen(node->path.c_str(), "wb");
    if (!f) {
        node->live = false;
        throw_input_error(target, 0, std::string("cannot create a file in its folder: ") + std::strerror(errno));
    }
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const int saved = errno;
    const bool closed = std::fclose(f) == 0;
    if (!written || !closed) {
        discard(node);
        throw_input_error(target, 0, std::string("write failed: ") + std::strerror(written ? errno : saved));
    }
}

void rename_into_place(TemporaryNode* node, const std::string& target) {
    if (std::rename(node->path.c_str(), target.c_str()) != 0) {
        const int saved = errno;
        discard(node);
        throw_input_error(target, 0, std::string("cannot rename the finished file into place: ") + std::strerror(saved));
    }
    node->live = false;
}

}  // namespace

struct OutputTransaction::Impl {
    struct Entry {
        TemporaryNode* node;
        std::string target;
    };
    std::vector<Entry> entries;
    std::vector<TemporaryNode*> created_dirs;  // in creation order (parents first)
    bool committed = false;

    void rollback() {
        for (Entry& e : entries)
            if (e.node->live) discard(e.node);
        for (auto it = created_dirs.rbegin(); it != created_dirs.rend(); ++it) {
            ::rmdir((*it)->path.c_str());  // only if empty
            (*it)->live = false;
        }
    }
};

namespace {
thread_local OutputTransaction::Impl* t_open = nullptr;
}

OutputTransaction::OutputTransaction() {
    if (t_open) return;
    own_ = std::make_unique<Impl>();
    t_open = own_.get();
}

OutputTransaction::~OutputTransaction() {
    if (!own_) return;
    t_open = nullptr;
    if (!own_->committed) own_->rollback();
}

void OutputTransaction::commit() {
    if (!own_ || own_->committed) return;
    own_->committed = true;
    t_open = nullptr;
    try {
        for (Impl::Entry& e : own_->entries) rename_into_place(e.node, e.target);
        for (TemporaryNode* d : own_->created_dirs) d->live = false;  // kept: they hold the outputs now
    } catch (...) {
        own_->rollback();
        throw;
    }
}

void write_output_file(const std::string& target, const std::string& bytes) {
    TemporaryNode* node = new_temporary(target);
    write_temporary(node, target, bytes);
    if (t_open)
        t_open->entries.push_back({node, target});
    else
        rename_into_place(node, target);
}

std::string output_temporary_for(const std::string& target) {
    if (!t_open) throw std::logic_error("output_temporary_for: no open OutputTransaction");
    TemporaryNode* node = new_temporary(target);
    t_open->entries.push_back({node, target});
    return node->path;
}

void create_output_directories(const std::string& dir) {
    std::vector<fs::path> missing;
    for (fs::path p = fs::absolute(dir); !p.empty() && !fs::exists(p); p = p.parent_path()) {
        missing.insert(missing.begin(), p);
        if (p == p.parent_path()) break;
    }
    for (const fs::path& p : missing) {
        std::error_code ec;
        fs::create_directory(p, ec);
        if (ec) throw InputError(dir + ": cannot create the folder: " + ec.message());
        if (t_open) t_open->created_dirs.push_back(push_node(p.string(), true));
    }
}

}  // namespace tv
