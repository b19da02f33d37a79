// output_transaction.h: all outputs of one command land together, or none of them does.
//
// While an OutputTransaction is open on a thread, every write_file_atomically (file_io.h) of that
// thread writes its file to a temporary beside the target, and commit() renames all of them into
// place once every write has succeeded. A transaction destroyed without commit (an exception on
// the way) removes its temporaries and the directories it created, and touches nothing that
// existed. SIGINT, SIGTERM and SIGHUP remove every live temporary of the process before the signal
// takes its usual effect. Without an open transaction a write is a transaction of its own.
//
// Used by the headless CLI around all outputs of a request (exports, renders, frames, video).
// Temporaries are named ".tv-PID-N.tmp.EXT" in the target's folder (EXT: the target's, for tools
// that choose a format by it): short, so a target name of 255 bytes still works, and hidden.
#pragma once

#include <memory>
#include <string>

namespace tv {

class OutputTransaction {
public:
    // Opens a transaction on this thread; one opened while another is open joins the outer one
    // (its commit and rollback are the outer's).
    OutputTransaction();
    ~OutputTransaction();  // rolls back unless committed
    OutputTransaction(const OutputTransaction&) = delete;
    OutputTransaction& operator=(const OutputTransaction&) = delete;

    // Renames every temporary to its target, in the order written. Throws InputError naming the
    // target when a rename fails (the remaining temporaries are removed).
    void commit();

    struct Impl;

private:
    std::unique_ptr<Impl> own_;  // null when joined to an outer transaction
};

// Writes `bytes` for `target`: to a temporary of the open transaction of this thread, or, when
// there is none, to a temporary renamed at once. Throws InputError naming the target on failure
// (no file left behind).
void write_output_file(const std::string& target, const std::string& bytes);

// For writers that make a file themselves (ffmpeg): a fresh temporary path beside `target`,
// renamed to it on commit and removed on rollback or signal. Needs an open transaction
// (std::logic_error otherwise).
std::string output_temporary_for(const std::string& target);

// Creates `dir` and its missing parents within the open transaction; on rollback the ones created
// here are removed again if they are empty. Without a transaction it just creates them.
void create_output_directories(const std::string& dir);

}  // namespace tv
