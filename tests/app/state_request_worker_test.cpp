// The background worker: jobs run off the UI thread, results are applied on it, a newer request of
// a lane supersedes older ones (queued: dropped; running: told, result discarded), errors arrive as
// messages. And the GUI script parser, which drives the window in the smoke test.
#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "app/state/gui_script.h"
#include "app/state/request_worker.h"
#include "motion/error.h"

namespace tv {
namespace {

using namespace std::chrono_literals;

std::vector<Completion> drain(RequestWorker& w) {
    EXPECT_TRUE(w.wait_idle(10.0));
    return w.take_completed();
}

TEST(RequestWorker, RunsOffThreadAndAppliesOnTheCaller) {
    RequestWorker w;
    const auto ui = std::this_thread::get_id();
    std::thread::id job_thread;
    int applied = 0;
    w.submit(Lane::kGenerate, "one", [&](const JobContext&) -> ApplyFn {
        job_thread = std::this_thread::get_id();
        return [&] { ++applied; };
    });
    auto done = drain(w);
    ASSERT_EQ(done.size(), 1u);
    EXPECT_NE(job_thread, ui);
    EXPECT_EQ(applied, 0);  // nothing touched UI state from the worker
    done[0].apply();
    EXPECT_EQ(applied, 1);
    EXPECT_TRUE(w.idle());
}

TEST(RequestWorker, NewerRequestSupersedesQueuedAndRunningOnesOfItsLane) {
    RequestWorker w;
    std::atomic<bool> release{false}, saw_superseded{false};
    std::atomic<int> ran{0};
    w.submit(Lane::kGenerate, "slow", [&](const JobContext& ctx) -> ApplyFn {
        ++ran;
        while (!release) std::this_thread::sleep_for(1ms);
        saw_superseded = ctx.superseded();
        return [] {};
    });
    while (!w.status().busy) std::this_thread::sleep_for(1ms);
    w.submit(Lane::kGenerate, "queued, then superseded", [&](const JobContext&) -> ApplyFn {
        ++ran;
        return [] {};
    });
    const std::uint64_t newest = w.submit(Lane::kGenerate, "newest", [&](const JobContext&) -> ApplyFn {
        ++ran;
        return [] {};
    });
    release = true;
    auto done = drain(w);
    ASSERT_EQ(done.size(), 1u);
    EXPECT_EQ(done[0].id, newest);
    EXPECT_EQ(done[0].label, "newest");
    EXPECT_TRUE(saw_superseded);  // the running job could have stopped early
    EXPECT_EQ(ran, 2);            // the queued one never ran
    EXPECT_EQ(w.superseded_count(), 2);
    EXPECT_EQ(w.latest(Lane::kGenerate), newest);
}

TEST(RequestWorker, LanesDoNotSupersedeEachOther) {
    RequestWorker w;
    std::atomic<bool> release{false};
    w.submit(Lane::kGenerate, "gen", [&](const JobContext&) -> ApplyFn {
        while (!release) std::this_thread::sleep_for(1ms);
        return [] {};
    });
    w.submit(Lane::kInterpolation, "alpha 0.5", [](const JobContext&) -> ApplyFn { return [] {}; });
    release = true;
    auto done = drain(w);
    ASSERT_EQ(done.size(), 2u);
    EXPECT_EQ(done[0].lane, Lane::kGenerate);  // submission order
    EXPECT_EQ(done[1].lane, Lane::kInterpolation);
}

TEST(RequestWorker, ErrorsArriveAsMessages) {
    RequestWorker w;
    w.submit(Lane::kModel, "load", [](const JobContext&) -> ApplyFn { throw std::runtime_error("bundle: tensor 'x' missing"); });
    auto done = drain(w);
    ASSERT_EQ(done.size(), 1u);
    EXPECT_FALSE(done[0].apply);
    EXPECT_EQ(done[0].error, "bundle: tensor 'x' missing");
    // The worker keeps working after a failure.
    w.submit(Lane::kModel, "load again", [](const JobContext&) -> ApplyFn { return [] {}; });
    done = drain(w);
    ASSERT_EQ(done.size(), 1u);
    EXPECT_TRUE(done[0].error.empty());
}

TEST(RequestWorker, ReportsProgressWhileBusy) {
    RequestWorker w;
    std::atomic<bool> release{false}, reported{false};
    w.submit(Lane::kGenerate, "gen 3", [&](const JobContext& ctx) -> ApplyFn {
        ctx.set_progress(0.5f, "decoding");
        reported = true;
        while (!release) std::this_thread::sleep_for(1ms);
        return [] {};
    });
    while (!reported) std::this_thread::sleep_for(1ms);
    const WorkerStatus s = w.status();
    EXPECT_TRUE(s.busy);
    EXPECT_EQ(s.label, "gen 3");
    EXPECT_EQ(s.status, "decoding");
    EXPECT_FLOAT_EQ(s.progress, 0.5f);
    EXPECT_FALSE(w.idle());
    release = true;
    drain(w);
    EXPECT_FALSE(w.status().busy);
}

TEST(RequestWorker, DestructionWithQueuedWorkDoesNotRunIt) {
    std::atomic<int> ran{0};
    {
        RequestWorker w;
        w.submit(Lane::kGenerate, "slow", [&](const JobContext& ctx) -> ApplyFn {
            ++ran;
            for (int i = 0; i < 200 && !ctx.superseded(); ++i) std::this_thread::sleep_for(1ms);
            return [] {};
        });
        while (!w.status().busy) std::this_thread::sleep_for(1ms);
        w.submit(Lane::kInterpolation, "never", [&](const JobContext&) -> ApplyFn {
            ++ran;
            return [] {};
        });
    }
    EXPECT_EQ(ran, 1);
}

TEST(GuiScript, ParsesCommandsAndArguments) {
    const auto cmds = parse_gui_script(
        "# smoke\nsize 1280 720\nprompt  a person walks forward  \nsamples 3\ngenerate\nwait\nwait 5\n"
        "interp_alpha 0.25\nmean on\nlayout row\nscreenshot /tmp/x.png\nquit\n",
        "s.txt");
    ASSERT_EQ(cmds.size(), 11u);
    EXPECT_EQ(cmds[0].name, "size");
    EXPECT_EQ(cmds[1].arg, "a person walks forward");
    EXPECT_EQ(cmds[1].line, 3);
    EXPECT_EQ(script_number(cmds[2]), 3);
    EXPECT_EQ(cmds[4].arg, "");
    EXPECT_DOUBLE_EQ(script_number(cmds[6]), 0.25);
}

TEST(GuiScript, BadLinesNameFileAndLine) {
    auto message = [](const std::string& text) {
        try {
            parse_gui_script(text, "s.txt");
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("generate\nfly away\n"), "s.txt:2: unknown command 'fly'");
    EXPECT_EQ(message("samples three"), "s.txt:1: 'samples' needs a number, got 'three'");
    EXPECT_EQ(message("generate now"), "s.txt:1: 'generate' takes no argument");
    EXPECT_EQ(message("prompt"), "s.txt:1: 'prompt' needs an argument");
    EXPECT_EQ(message("size 10 10"), "s.txt:1: 'size' needs two whole numbers W H of 64..16384 pixels, got '10 10'");
    // Not whole pixels: these once reached the window as a height of 0, which X answers by abort().
    EXPECT_EQ(message("size 64.5 720"), "s.txt:1: 'size' needs two whole numbers W H of 64..16384 pixels, got '64.5 720'");
    EXPECT_EQ(message("size 1280 1e3"), "s.txt:1: 'size' needs two whole numbers W H of 64..16384 pixels, got '1280 1e3'");
    EXPECT_EQ(message("camera sideways"), "s.txt:1: 'camera' takes front|side|top|auto|follow");
    EXPECT_EQ(message("dialog print"), "s.txt:1: 'dialog' takes import|export|snapshot|model");
    EXPECT_EQ(message("import"), "s.txt:1: 'import' needs an argument");
    EXPECT_EQ(message("wait soon"), "s.txt:1: 'wait' takes an optional number, got 'soon'");
    EXPECT_EQ(message("mean maybe"), "s.txt:1: 'mean' takes on|off");
}

}  // namespace
}  // namespace tv
