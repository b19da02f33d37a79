// gui_script.h: the test hook of the window (`--gui-script FILE`): a tiny line-based script that
// drives the real window like a user would, so the xvfb smoke test and the --bench run exercise the
// same code paths as a person at the keyboard.
//
// One command per line, `#` starts a comment, arguments are the rest of the line:
//   size W H               resize the window (before anything is drawn, for reproducible shots)
//   prompt TEXT            type TEXT into the prompt box          samples N / seed S / fact F
//   duration SECONDS       set the duration                       mean on|off
//   generate               press Enter in the prompt box
//   wait [SECONDS]         run frames until the worker is idle (default timeout 60 s; timing out fails)
//   frames N               run N frames (animation, layout settle)
//   frame N / play / pause set the timeline
//   interp_a TEXT / interp_b TEXT / interp_alpha A / interp_strip K
//   interp_a_file FILE     end A is a motion file (encoded with the motion encoder)
//   import FILE            import a motion file (BVH, NPY, KIT fke CSV)
//   export FILE            export the selected samples (.glb .gltf .bvh .npy), as the dialog would
//   snapshot FILE          save the viewport as PNG, as the dialog would
//   interp_sweep N         move the slider through N new positions, each decoded (benchmark)
//   layout overlay|row     camera front|side|top|auto|follow
//   dialog import|export|snapshot|model   open that file dialog (for screenshots of it)
//   expect_samples N       fail (exit 1) unless N samples are on screen
//   screenshot FILE        save the whole window as PNG
//   quit                   end the script (exit 0 unless an expectation failed)
#pragma once

#include <string>
#include <vector>

namespace tv {

// One per command above; the parser and the runner (app/gui/script_runner.cpp) share it.
enum class ScriptOp {
    kSize, kPrompt, kSamples, kSeed, kFact, kDuration, kMean, kGenerate, kWait, kFrames, kFrame, kPlay, kPause,
    kInterpA, kInterpAFile, kInterpB, kInterpAlpha, kInterpStrip, kInterpSweep, kImport, kExport, kSnapshot,
    kLayout, kCamera, kDialog, kExpectSamples, kScreenshot, kQuit,
};

struct GuiScriptCommand {
    ScriptOp op = ScriptOp::kQuit;
    std::string name;  // as written, for messages
    std::string arg;  // rest of the line, trimmed
    int line = 0;
};

// Parses and validates (known command, argument present and well-formed where numeric). Throws
// InputError "FILE:LINE: ..." on the first bad line.
std::vector<GuiScriptCommand> parse_gui_script(const std::string& text, const std::string& path);

// Numeric argument helpers used by the runner (validated already by the parser).
double script_number(const GuiScriptCommand& c);

}  // namespace tv
