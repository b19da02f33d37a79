// The window against a display that goes away: the X server is killed while the window runs and
// the worker thread is still loading the model. The process must end with exit 1 and a message,
// never a crash (Xlib's default handler exits under the worker's feet: exit 139 in 5 of 8 runs).
// Skipped when Xvfb or xwininfo (x11-utils) is not installed.
#include <gtest/gtest.h>

#include <string>

#include "tests/test_support.h"

namespace tv {
namespace {

TEST(GuiRobust, LosingTheXServerEndsCleanly) {
    if (test::run_command("command -v Xvfb") != 0) GTEST_SKIP() << "skipped: Xvfb not installed";
    if (test::run_command("command -v xwininfo") != 0) GTEST_SKIP() << "skipped: xwininfo (x11-utils) not installed";
    for (int run = 0; run < 4; ++run) {
        const std::string display = ":" + std::to_string(180 + run);
        // Kill the server 0 .. 1.5 s after the window appears, while the model loads. Waiting for
        // the window rather than a fixed time after the start: on a loaded machine the process
        // took more than 1.5 s to reach the display, and the kill came before it.
        // The server counts as up when it answers, not when its socket exists: under load the
        // window once failed to open a display whose socket check had passed ("Failed to open
        // display").
        const std::string script = "Xvfb " + display + " -screen 0 1280x720x24 >/dev/null 2>&1 & xp=$!; "
                                   "for i in $(seq 300); do xwininfo -display " + display +
                                   " -root >/dev/null 2>&1 && break; sleep 0.1; done; "
                                   "DISPLAY=" + display + " " + std::string(TEMOS_VIZ_BINARY) + " & ap=$!; "
                                   "for i in $(seq 300); do xwininfo -display " + display +
                                   " -root -tree 2>/dev/null | grep -q temos-viz && break; sleep 0.1; done; sleep " +
                                   std::to_string(0.5 * run) + "; kill $xp; wait $ap; echo rc=$?";
        std::string log;
        test::run_command("sh -c '" + script + "'", &log);
        EXPECT_NE(log.find("rc=1"), std::string::npos) << log;
        EXPECT_NE(log.find("the connection to the X server was lost"), std::string::npos) << log;
    }
}

}  // namespace
}  // namespace tv
