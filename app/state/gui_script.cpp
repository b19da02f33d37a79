// gui_script.cpp: see gui_script.h.
#include "app/state/gui_script.h"

#include <cctype>
#include <cstdlib>
#include <map>
#include <sstream>

#include "motion/error.h"

namespace tv {

namespace {

enum class Arg { kNone, kText, kNumber, kOptionalNumber, kTwoNumbers, kWord };

struct CommandSpec {
    ScriptOp op;
    Arg arg;
};

const std::map<std::string, CommandSpec>& commands() {
    static const std::map<std::string, CommandSpec> k = {
        {"size", {ScriptOp::kSize, Arg::kTwoNumbers}},
        {"prompt", {ScriptOp::kPrompt, Arg::kText}},
        {"samples", {ScriptOp::kSamples, Arg::kNumber}},
        {"seed", {ScriptOp::kSeed, Arg::kNumber}},
        {"fact", {ScriptOp::kFact, Arg::kNumber}},
        {"duration", {ScriptOp::kDuration, Arg::kNumber}},
        {"mean", {ScriptOp::kMean, Arg::kWord}},
        {"generate", {ScriptOp::kGenerate, Arg::kNone}},
        {"wait", {ScriptOp::kWait, Arg::kOptionalNumber}},
        {"frames", {ScriptOp::kFrames, Arg::kNumber}},
        {"frame", {ScriptOp::kFrame, Arg::kNumber}},
        {"play", {ScriptOp::kPlay, Arg::kNone}},
        {"pause", {ScriptOp::kPause, Arg::kNone}},
        {"interp_a", {ScriptOp::kInterpA, Arg::kText}},
        {"interp_a_file", {ScriptOp::kInterpAFile, Arg::kText}},
        {"interp_b", {ScriptOp::kInterpB, Arg::kText}},
        {"interp_alpha", {ScriptOp::kInterpAlpha, Arg::kNumber}},
        {"interp_strip", {ScriptOp::kInterpStrip, Arg::kNumber}},
        {"interp_sweep", {ScriptOp::kInterpSweep, Arg::kNumber}},
        {"import", {ScriptOp::kImport, Arg::kText}},
        {"export", {ScriptOp::kExport, Arg::kText}},
        {"snapshot", {ScriptOp::kSnapshot, Arg::kText}},
        {"layout", {ScriptOp::kLayout, Arg::kWord}},
        {"camera", {ScriptOp::kCamera, Arg::kWord}},
        {"dialog", {ScriptOp::kDialog, Arg::kWord}},
        {"expect_samples", {ScriptOp::kExpectSamples, Arg::kNumber}},
        {"screenshot", {ScriptOp::kScreenshot, Arg::kText}},
        {"quit", {ScriptOp::kQuit, Arg::kNone}},
    };
    return k;
}

std::string trim(const std::string& s) {
    size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return s.substr(b, e - b);
}

bool is_number(const std::string& s) {
    if (s.empty()) return false;
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    return end && *end == '\0';
}

}  // namespace

std::vector<GuiScriptCommand> parse_gui_script(const std::string& text, const std::string& path) {
    std::vector<GuiScriptCommand> out;
    std::istringstream in(text);
    std::string raw;
    int line = 0;
    while (std::getline(in, raw)) {
        ++line;
        const std::string s = trim(raw);
        if (s.empty() || s[0] == '#') continue;
        const size_t sp = s.find_first_of(" \t");
        GuiScriptCommand c;
        c.name = s.substr(0, sp);
        c.arg = sp == std::string::npos ? "" : trim(s.substr(sp));
        c.line = line;
        auto it = commands().find(c.name);
        if (it == commands().end()) throw_input_error(path, line, "unknown command '" + c.name + "'");
        c.op = it->second.op;
        switch (it->second.arg) {
            case Arg::kNone:
                if (!c.arg.empty()) throw_input_error(path, line, "'" + c.name + "' takes no argument");
                break;
            case Arg::kText:
            case Arg::kWord:
                if (c.arg.empty()) throw_input_error(path, line, "'" + c.name + "' needs an argument");
                break;
            case Arg::kNumber:
                if (!is_number(c.arg)) throw_input_error(path, line, "'" + c.name + "' needs a number, got '" + c.arg + "'");
                break;
            case Arg::kOptionalNumber:
                if (!c.arg.empty() && !is_number(c.arg))
                    throw_input_error(path, line, "'" + c.name + "' takes an optional number, got '" + c.arg + "'");
                break;
            case Arg::kTwoNumbers: {
                std::istringstream a(c.arg);
                std::string w, h, extra;
                a >> w >> h >> extra;
                // Whole pixels only: "64.5" or "1e3" must not reach the window as a truncated 0.
                const auto pixels = [](const std::string& v) {
                    return !v.empty() && v.size() <= 5 && v.find_first_not_of("0123456789") == std::string::npos ? std::atoi(v.c_str()) : -1;
                };
                if (!extra.empty() || pixels(w) < 64 || pixels(h) < 64 || pixels(w) > 16384 || pixels(h) > 16384)
                    throw_input_error(path, line, "'size' needs two whole numbers W H of 64..16384 pixels, got '" + c.arg + "'");
                break;
            }
        }
        if (c.op == ScriptOp::kMean && c.arg != "on" && c.arg != "off") throw_input_error(path, line, "'mean' takes on|off");
        if (c.op == ScriptOp::kDialog && c.arg != "import" && c.arg != "export" && c.arg != "snapshot" && c.arg != "model")
            throw_input_error(path, line, "'dialog' takes import|export|snapshot|model");
        if (c.op == ScriptOp::kLayout && c.arg != "overlay" && c.arg != "row") throw_input_error(path, line, "'layout' takes overlay|row");
        if (c.op == ScriptOp::kCamera && c.arg != "front" && c.arg != "side" && c.arg != "top" && c.arg != "auto" && c.arg != "follow")
            throw_input_error(path, line, "'camera' takes front|side|top|auto|follow");
        out.push_back(c);
    }
    return out;
}

double script_number(const GuiScriptCommand& c) { return std::atof(c.arg.c_str()); }

}  // namespace tv
