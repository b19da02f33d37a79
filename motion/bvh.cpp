// bvh.cpp: BVH parsing (hierarchy + motion) and forward kinematics. See bvh.h for the conventions.
//
// The parser is iterative (no recursion, so a fuzzed file with 100k nested braces cannot overflow
// the stack) and never trusts a count from the file to size an allocation.
#include "motion/bvh.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <string_view>
#include <unordered_map>

#include <glm/mat3x3.hpp>

#include "motion/error.h"
#include "motion/file_io.h"

namespace tv {
namespace {

constexpr int kMaxJoints = 100000;  // far beyond any real skeleton; bounds a hostile file

struct Token {
    std::string_view text;
    int line;
};

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// A printable, bounded excerpt of a token for messages (fuzzed files contain anything).
std::string quote(std::string_view s) {
    std::string out = "'";
    for (size_t i = 0; i < s.size() && i < 40; ++i) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        if (c >= 32 && c < 127) out += static_cast<char>(c);
        else out += '?';
    }
    if (s.size() > 40) out += "...";
    return out + "'";
}

// Parses a whole token as a finite double; returns false when it is not a number at all.
// NaN and infinities are reported separately (they parse, but are not acceptable values).
enum class NumberStatus { kOk, kNotNumber, kNotFinite };
NumberStatus parse_double(std::string_view s, double& value) {
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return NumberStatus::kNotNumber;
    const char* end = s.data() + s.size();
    auto result = std::from_chars(s.data(), end, value);
    if (result.ec == std::errc::result_out_of_range) return NumberStatus::kNotFinite;
    if (result.ec != std::errc() || result.ptr != end) return NumberStatus::kNotNumber;
    if (!std::isfinite(value)) return NumberStatus::kNotFinite;
    return NumberStatus::kOk;
}

bool parse_channel(std::string_view s, BvhChannel& channel) {
    static const struct { const char* name; BvhChannel channel; } kNames[] = {
        {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition},
        {"Zposition", BvhChannel::kZposition}, {"Xrotation", BvhChannel::kXrotation},
        {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation},
    };
    for (const auto& n : kNames)
        if (iequals(s, n.name)) { channel = n.channel; return true; }
    return false;
}

// Splits text into lines (without their terminators): LF, CRLF, or CR alone (old Mac files); a
// UTF-8 byte order mark before the first line is skipped.
std::vector<std::string_view> split_lines(std::string_view text) {
    std::vector<std::string_view> lines;
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    const char terminator = text.find('\n') == std::string_view::npos && text.find('\r') != std::string_view::npos ? '\r' : '\n';
    size_t start = 0;
    while (start <= text.size()) {
        size_t end = text.find(terminator, start);
        if (end == std::string_view::npos) {
            if (start < text.size()) lines.push_back(text.substr(start));
            break;
        }
        lines.push_back(text.substr(start, end - start));
        start = end + 1;
    }
    return lines;
}

void split_tokens(std::string_view line, int line_number, std::vector<Token>& out) {
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        size_t start = i;
        while (i < line.size() && !is_space(line[i])) ++i;
        if (i > start) out.push_back({line.substr(start, i - start), line_number});
    }
}

class HierarchyParser {
public:
    HierarchyParser(const std::string& source, const std::vector<std::string_view>& lines, BvhMotion& motion)
        : source_(source), lines_(lines), motion_(motion) {}

    // Parses from the first line up to MOTION; returns the index of the line after MOTION.
    size_t parse() {
        size_t line_index = 0;
        std::vector<Token> tokens;
        // Tokenise until the MOTION keyword, which must start a line.
        for (; line_index < lines_.size(); ++line_index) {
            size_t before = tokens.size();
            split_tokens(lines_[line_index], static_cast<int>(line_index) + 1, tokens);
            if (tokens.size() > before && iequals(tokens[before].text, "MOTION")) {
                motion_line_ = static_cast<int>(line_index) + 1;
                tokens.resize(before);
                break;
            }
        }
        const int last_line = static_cast<int>(lines_.size());
        if (tokens.empty()) fail(motion_line_ ? motion_line_ : 1, "empty hierarchy (expected HIERARCHY)");
        if (!iequals(tokens[0].text, "HIERARCHY"))
            fail(tokens[0].line, "expected HIERARCHY, found " + quote(tokens[0].text));

        size_t i = 1;
        auto next = [&](const char* what) -> const Token& {
            if (i >= tokens.size())
                fail(motion_line_ ? motion_line_ : last_line,
                     std::string(motion_line_ ? "hierarchy ends before " : "file truncated: expected ") + what);
            return tokens[i++];
        };

        std::vector<int> stack;              // open joints
        std::vector<bool> has_offset, has_channels;
        while (i < tokens.size()) {
            const Token& t = tokens[i++];
            if (iequals(t.text, "ROOT") || iequals(t.text, "JOINT")) {
                const bool root = iequals(t.text, "ROOT");
                if (root && !stack.empty()) fail(t.line, "ROOT inside joint '" + motion_.joints[stack.back()].name + "'");
                if (!root && stack.empty()) fail(t.line, "JOINT outside any ROOT");
                // The name is the rest of the line (names with spaces exist), minus a trailing '{'.
                std::string name;
                bool brace_on_line = false;
                while (i < tokens.size() && tokens[i].line == t.line) {
                    if (tokens[i].text == "{") { brace_on_line = true; ++i; break; }
                    if (!name.empty()) name += ' ';
                    name.append(tokens[i].text);
                    ++i;
                }
                if (name.empty()) fail(t.line, std::string(root ? "ROOT" : "JOINT") + " without a name");
                if (!brace_on_line) expect_brace(next("'{'"));
                open_joint(name, stack, t.line, false);
                has_offset.push_back(false);
                has_channels.push_back(false);
            } else if (iequals(t.text, "End")) {
                const Token& site = next("'Site'");
                if (!iequals(site.text, "Site")) fail(site.line, "expected 'Site' after 'End', found " + quote(site.text));
                if (stack.empty()) fail(t.line, "End Site outside any joint");
                if (motion_.joints[stack.back()].end_site) fail(t.line, "End Site inside an End Site");
                expect_brace(next("'{'"));
                open_joint(motion_.joints[stack.back()].name + "_End", stack, t.line, true);
                has_offset.push_back(false);
                has_channels.push_back(true);  // an End Site has none, and needs none
            } else if (iequals(t.text, "OFFSET")) {
                if (stack.empty()) fail(t.line, "OFFSET outside any joint");
                const int j = stack.back();
                if (has_offset[j]) fail(t.line, "second OFFSET for joint '" + motion_.joints[j].name + "'");
                for (int k = 0; k < 3; ++k) {
                    const Token& v = next("an OFFSET value");
                    motion_.joints[j].offset[k] = number(v, "OFFSET value");
                }
                has_offset[j] = true;
            } else if (iequals(t.text, "CHANNELS")) {
                if (stack.empty()) fail(t.line, "CHANNELS outside any joint");
                const int j = stack.back();
                BvhJoint& joint = motion_.joints[j];
                if (joint.end_site) fail(t.line, "CHANNELS in an End Site ('" + joint.name + "')");
                if (has_channels[j]) fail(t.line, "second CHANNELS for joint '" + joint.name + "'");
                const Token& count_token = next("a channel count");
                double count_value = 0;
                if (parse_double(count_token.text, count_value) != NumberStatus::kOk || count_value != std::floor(count_value) ||
                    count_value < 0 || count_value > 6)
                    fail(count_token.line, "channel count must be an integer 0..6, found " + quote(count_token.text));
                const int count = static_cast<int>(count_value);
                joint.first_channel = motion_.num_channels;
                for (int k = 0; k < count; ++k) {
                    const Token& c = next("a channel name");
                    BvhChannel channel;
                    if (!parse_channel(c.text, channel))
                        fail(c.line, "unknown channel " + quote(c.text) + " for joint '" + joint.name +
                                         "' (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
                    for (BvhChannel existing : joint.channels)
                        if (existing == channel)
                            fail(c.line, "channel " + quote(c.text) + " listed twice for joint '" + joint.name + "'");
                    joint.channels.push_back(channel);
                }
                motion_.num_channels += count;
                has_channels[j] = true;
            } else if (t.text == "}") {
                if (stack.empty()) fail(t.line, "unmatched '}'");
                const int j = stack.back();
                if (!has_offset[j]) fail(t.line, "joint '" + motion_.joints[j].name + "' has no OFFSET");
                if (!has_channels[j]) fail(t.line, "joint '" + motion_.joints[j].name + "' has no CHANNELS");
                stack.pop_back();
            } else if (t.text == "{") {
                fail(t.line, "unexpected '{'");
            } else {
                fail(t.line, "unexpected " + quote(t.text) + " in HIERARCHY");
            }
        }
        if (!stack.empty()) {
            const BvhJoint& open = motion_.joints[stack.back()];
            fail(motion_line_ ? motion_line_ : last_line,
                 "unclosed '{' of joint '" + open.name + "' (opened at line " + std::to_string(open.line) + ")" +
                     (motion_line_ ? "" : "; file truncated?"));
        }
        if (!motion_line_) fail(last_line, "missing MOTION section");
        if (motion_.joints.empty()) fail(motion_line_, "HIERARCHY has no ROOT");
        if (motion_.num_channels == 0) fail(motion_line_, "HIERARCHY has no channels");
        return static_cast<size_t>(motion_line_);  // index of the line after MOTION
    }

    int motion_line() const { return motion_line_; }

private:
    [[noreturn]] void fail(int line, const std::string& message) const { throw_input_error(source_, line, message); }

    void expect_brace(const Token& t) const {
        if (t.text != "{") fail(t.line, "expected '{', found " + quote(t.text));
    }

    double number(const Token& t, const char* what) const {
        double v = 0;
        switch (parse_double(t.text, v)) {
            case NumberStatus::kOk: return v;
            case NumberStatus::kNotFinite: fail(t.line, std::string(what) + " is not finite: " + quote(t.text));
            case NumberStatus::kNotNumber: break;
        }
        fail(t.line, std::string(what) + " is not a number: " + quote(t.text));
    }

    void open_joint(const std::string& name, std::vector<int>& stack, int line, bool end_site) {
        if (static_cast<int>(motion_.joints.size()) >= kMaxJoints)
            fail(line, "more than " + std::to_string(kMaxJoints) + " joints");
        if (!end_site) {
            const auto [it, fresh] = first_line_of_name_.emplace(name, line);
            if (!fresh)
                fail(line, "joint name '" + name + "' again (first on line " + std::to_string(it->second) +
                               "): joints are found by name, so each must be unique");
        }
        BvhJoint joint;
        joint.name = name;
        joint.parent = stack.empty() ? -1 : stack.back();
        joint.end_site = end_site;
        joint.line = line;
        joint.first_channel = motion_.num_channels;
        motion_.joints.push_back(std::move(joint));
        stack.push_back(static_cast<int>(motion_.joints.size()) - 1);
    }

    const std::string& source_;
    const std::vector<std::string_view>& lines_;
    BvhMotion& motion_;
    std::unordered_map<std::string, int> first_line_of_name_;  // joint (not End Site) names
    int motion_line_ = 0;
};

bool blank(std::string_view line) {
    for (char c : line)
        if (!is_space(c)) return false;
    return true;
}

// Reads "Keyword: value" where the keyword may be one or two words ("Frame Time:"), the colon
// attached or not. Returns the value token.
std::string_view header_value(const std::string& source, std::string_view line, int line_number,
                              const char* keyword) {
    std::vector<Token> tokens;
    split_tokens(line, line_number, tokens);
    std::string joined;
    size_t i = 0;
    std::string_view value;
    for (; i < tokens.size(); ++i) {
        std::string_view t = tokens[i].text;
        size_t colon = t.find(':');
        if (colon != std::string_view::npos) {
            if (!joined.empty()) joined += ' ';
            joined.append(t.substr(0, colon));
            if (colon + 1 < t.size()) value = t.substr(colon + 1);
            else if (i + 1 < tokens.size()) value = tokens[++i].text;
            ++i;
            break;
        }
        if (!joined.empty()) joined += ' ';
        joined.append(t);
    }
    if (!iequals(joined, keyword) || value.empty() || i != tokens.size())
        throw_input_error(source, line_number, std::string("expected '") + keyword + ": <number>', found " + quote(line));
    return value;
}

}  // namespace

const char* bvh_channel_name(BvhChannel channel) {
    switch (channel) {
        case BvhChannel::kXposition: return "Xposition";
        case BvhChannel::kYposition: return "Yposition";
        case BvhChannel::kZposition: return "Zposition";
        case BvhChannel::kXrotation: return "Xrotation";
        case BvhChannel::kYrotation: return "Yrotation";
        case BvhChannel::kZrotation: return "Zrotation";
    }
    return "?";
}

int BvhMotion::find_joint(const std::string& name) const {
    for (size_t j = 0; j < joints.size(); ++j)
        if (joints[j].name == name) return static_cast<int>(j);
    return -1;
}

BvhMotion parse_bvh(const std::string& text, const std::string& source) {
    BvhMotion motion;
    motion.source = source;
    const std::vector<std::string_view> lines = split_lines(text);
    HierarchyParser hierarchy(source, lines, motion);
    size_t index = hierarchy.parse();  // the line after MOTION

    auto next_nonblank = [&](const char* what) -> size_t {
        while (index < lines.size() && blank(lines[index])) ++index;
        if (index >= lines.size())
            throw_input_error(source, static_cast<int>(lines.size()), std::string("file truncated: expected ") + what);
        return index++;
    };

    // Frames:
    size_t frames_line = next_nonblank("'Frames: <number>'");
    std::string_view frames_text = header_value(source, lines[frames_line], static_cast<int>(frames_line) + 1, "Frames");
    double frames_value = 0;
    if (parse_double(frames_text, frames_value) != NumberStatus::kOk || frames_value != std::floor(frames_value))
        throw_input_error(source, static_cast<int>(frames_line) + 1, "Frames is not an integer: " + quote(frames_text));
    if (frames_value <= 0)
        throw_input_error(source, static_cast<int>(frames_line) + 1,
                          frames_value == 0 ? "zero frames (Frames: 0)" : "negative Frames: " + quote(frames_text));
    if (frames_value > 2e9) throw_input_error(source, static_cast<int>(frames_line) + 1, "Frames too large: " + quote(frames_text));
    const long long declared = static_cast<long long>(frames_value);

    // Frame Time:
    size_t time_line = next_nonblank("'Frame Time: <seconds>'");
    std::string_view time_text = header_value(source, lines[time_line], static_cast<int>(time_line) + 1, "Frame Time");
    double frame_time = 0;
    NumberStatus status = parse_double(time_text, frame_time);
    if (status != NumberStatus::kOk || frame_time <= 0)
        throw_input_error(source, static_cast<int>(time_line) + 1,
                          "Frame Time must be a positive finite number of seconds, found " + quote(time_text));
    // Bounded so that resampling to 12.5 fps stays finite and a float fps stays meaningful: 100 kHz
    // to one frame a minute is far wider than any capture.
    if (frame_time < 1e-5 || frame_time > 60.0)
        throw_input_error(source, static_cast<int>(time_line) + 1,
                          "Frame Time " + quote(time_text) + " s is implausible (expected 0.00001 .. 60 s per frame)");
    motion.frame_time = frame_time;

    // Frame lines: exactly `declared` non-blank lines of num_channels numbers each.
    const int channels = motion.num_channels;
    // Reserve from what the file can actually hold, never from the header alone.
    const size_t remaining = lines.size() - index;
    motion.values.reserve(static_cast<size_t>(std::min<long long>(declared, static_cast<long long>(remaining))) * channels);
    long long frame = 0;
    for (; index < lines.size(); ++index) {
        std::string_view line = lines[index];
        if (blank(line)) continue;
        const int line_number = static_cast<int>(index) + 1;
        if (frame >= declared)
            throw_input_error(source, line_number,
                              "more frame lines than the " + std::to_string(declared) + " declared by 'Frames:'");
        int found = 0;
        size_t i = 0;
        while (i < line.size()) {
            while (i < line.size() && is_space(line[i])) ++i;
            size_t start = i;
            while (i < line.size() && !is_space(line[i])) ++i;
            if (i == start) break;
            std::string_view token = line.substr(start, i - start);
            ++found;
            if (found > channels) continue;  // keep counting to report the real number
            double v = 0;
            switch (parse_double(token, v)) {
                case NumberStatus::kOk: break;
                case NumberStatus::kNotFinite:
                    throw_input_error(source, line_number,
                                      "value " + std::to_string(found) + " of frame " + std::to_string(frame + 1) +
                                          " is not finite: " + quote(token));
                case NumberStatus::kNotNumber:
                    throw_input_error(source, line_number,
                                      "value " + std::to_string(found) + " of frame " + std::to_string(frame + 1) +
                                          " is not a number: " + quote(token));
            }
            motion.values.push_back(v);
        }
        if (found != channels)
            throw_input_error(source, line_number,
                              "frame " + std::to_string(frame + 1) + ": expected " + std::to_string(channels) +
                                  " values (the channels of the HIERARCHY), found " + std::to_string(found));
        ++frame;
    }
    if (frame < declared)
        throw_input_error(source, static_cast<int>(lines.size()),
                          "file truncated: 'Frames:' declares " + std::to_string(declared) + " frames, found " +
                              std::to_string(frame));
    motion.frames = static_cast<int>(declared);
    return motion;
}

BvhMotion read_bvh(const std::string& path) { return parse_bvh(read_file(path), path); }

namespace {

// Rotation by `degrees` about one axis (0 = X, 1 = Y, 2 = Z), for column vectors.
glm::dmat3 axis_rotation(int axis, double degrees) {
    const double r = degrees * (3.14159265358979323846 / 180.0);
    const double c = std::cos(r), s = std::sin(r);
    glm::dmat3 m(1.0);  // glm is column-major: m[col][row]
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    m[a][a] = c;
    m[b][a] = -s;
    m[a][b] = s;
    m[b][b] = c;
    return m;
}

}  // namespace

std::vector<glm::dvec3> bvh_world_positions(const BvhMotion& motion) {
    const size_t n = motion.joints.size();
    std::vector<glm::dvec3> positions(static_cast<size_t>(motion.frames) * n);
    std::vector<glm::dmat3> rotation(n);
    for (int f = 0; f < motion.frames; ++f) {
        const double* values = motion.frame_values(f);
        glm::dvec3* out = positions.data() + static_cast<size_t>(f) * n;
        for (size_t j = 0; j < n; ++j) {
            const BvhJoint& joint = motion.joints[j];
            glm::dvec3 translation = joint.offset;
            glm::dmat3 local(1.0);
            for (size_t c = 0; c < joint.channels.size(); ++c) {
                const double v = values[joint.first_channel + static_cast<int>(c)];
                switch (joint.channels[c]) {
                    case BvhChannel::kXposition: translation.x = v; break;
                    case BvhChannel::kYposition: translation.y = v; break;
                    case BvhChannel::kZposition: translation.z = v; break;
                    case BvhChannel::kXrotation: local = local * axis_rotation(0, v); break;
                    case BvhChannel::kYrotation: local = local * axis_rotation(1, v); break;
                    case BvhChannel::kZrotation: local = local * axis_rotation(2, v); break;
                }
            }
            if (joint.parent < 0) {
                out[j] = translation;
                rotation[j] = local;
            } else {
                out[j] = out[joint.parent] + rotation[joint.parent] * translation;
                rotation[j] = rotation[joint.parent] * local;
            }
        }
    }
    return positions;
}

}  // namespace tv
