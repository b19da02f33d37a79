// script_runner.h: runs a --gui-script (app/state/gui_script.h) in the real window, one frame at a
// time, as a user at the keyboard would, and prints the benchmark figures of --bench.
#pragma once

#include <string>
#include <vector>

#include "app/gui/gui_state.h"
#include "app/state/gui_script.h"

namespace tv {

class ScriptRunner {
public:
    ScriptRunner(GuiState& state, std::vector<GuiScriptCommand> script, std::string path);

    // Runs commands until one needs frames to pass. Called at the start of each frame; closes the
    // window when the script is done.
    void tick();
    // The slider sweep asks for its next position once the previous one is decoded.
    void on_event(const SessionEvent& e);
    // After the frame was drawn: the pending `screenshot`, if any.
    void take_pending_screenshot();
    void print_bench() const;
    // A failed expectation, a worker error or a timeout: the process exits 1.
    bool failed() const { return failed_; }
    void fail_on_error() { failed_ = true; }

private:
    void run_command(const GuiScriptCommand& c);
    void fail(const GuiScriptCommand& c, const std::string& why);
    void sweep_step();

    GuiState& s_;
    std::vector<GuiScriptCommand> script_;
    std::string path_;
    size_t pc_ = 0;
    int wait_frames_ = 0;
    bool wait_idle_ = false;
    bool stop_ = false;  // the current command needs frames to pass
    double deadline_ = 0;
    std::string pending_screenshot_;
    bool failed_ = false;
};

}  // namespace tv
