// kit.cpp: KIT-ML {id}_fke.csv and {id}_annotations.json readers.
#include "motion/kit.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <nlohmann/json.hpp>

#include "motion/error.h"
#include "motion/file_io.h"

namespace tv {
namespace {

constexpr int kColumns = 1 + 3 * kNumJoints;  // index + 63

std::vector<std::string> split_csv_line(const std::string& line) {
    std::vector<std::string> cells;
    size_t start = 0;
    while (true) {
        const size_t comma = line.find(',', start);
        cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    for (std::string& c : cells) {
        size_t a = 0, b = c.size();
        while (a < b && (c[a] == ' ' || c[a] == '\t')) ++a;
        while (b > a && (c[b - 1] == ' ' || c[b - 1] == '\t')) --b;
        c = c.substr(a, b - a);
    }
    return cells;
}

bool parse_number(const std::string& cell, double& out) {
    if (cell.empty()) return false;
    errno = 0;
    char* end = nullptr;
    out = std::strtod(cell.c_str(), &end);
    return end == cell.c_str() + cell.size() && errno != ERANGE;
}

}  // namespace

Motion parse_kit_fke_csv(const std::string& text, const std::string& name) {
    Motion m;
    m.fps = kKitFps;
    size_t pos = 0;
    int line_no = 0;
    bool first = true;
    while (pos < text.size()) {
        size_t nl = text.find('\n', pos);
        std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
        pos = nl == std::string::npos ? text.size() : nl + 1;
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos) continue;  // blank lines
        const std::vector<std::string> cells = split_csv_line(line);
        double v = 0.0;
        const bool header = first && !parse_number(cells.size() > 1 ? cells[1] : cells[0], v);
        first = false;
        if (static_cast<int>(cells.size()) != kColumns)
            throw_input_error(name, line_no,
                              "expected " + std::to_string(kColumns) + " columns (index + 21 joints x 3), found " +
                                  std::to_string(cells.size()));
        if (header) {
            static const char* kAxes[3] = {"_tx", "_ty", "_tz"};
            for (int j = 0; j < kNumJoints; ++j)
                for (int a = 0; a < 3; ++a) {
                    const std::string expected = std::string(joint_code(j)) + kAxes[a];
                    const std::string& got = cells[1 + 3 * j + a];
                    if (got != expected)
                        throw_input_error(name, line_no,
                                          "header column " + std::to_string(2 + 3 * j + a) + " is '" + got +
                                              "', expected '" + expected + "' (MMM joint order)");
                }
            continue;
        }
        for (int c = 0; c < kColumns; ++c)
            if (!parse_number(cells[c], v) || !std::isfinite(v))
                throw_input_error(name, line_no,
                                  "column " + std::to_string(c + 1) + ": '" + cells[c] + "' is not a finite number");
        for (int j = 0; j < kNumJoints; ++j) {
            double xyz[3];
            for (int a = 0; a < 3; ++a) parse_number(cells[1 + 3 * j + a], xyz[a]);
            m.joints.emplace_back(static_cast<float>(xyz[0]), static_cast<float>(xyz[1]), static_cast<float>(xyz[2]));
        }
    }
    if (m.frames() == 0) throw_input_error(name, 0, "no frames (an fke CSV needs at least one data row)");
    return m;
}

Motion read_kit_fke_csv(const std::string& path) {
    Motion m = parse_kit_fke_csv(read_file(path), path);
    m.provenance.source = path;
    const size_t slash = path.find_last_of('/');
    std::string base = path.substr(slash == std::string::npos ? 0 : slash + 1);
    const std::string suffix = "_fke.csv";
    if (base.size() > suffix.size() && base.compare(base.size() - suffix.size(), suffix.size(), suffix) == 0)
        base = base.substr(0, base.size() - suffix.size());
    m.label = base;
    return m;
}

std::vector<std::string> parse_kit_annotations(const std::string& text, const std::string& name) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw_input_error(name, 0, std::string("invalid JSON: ") + e.what());
    }
    if (!j.is_array()) throw_input_error(name, 0, "expected a JSON list of annotation strings");
    std::vector<std::string> out;
    for (size_t i = 0; i < j.size(); ++i) {
        if (!j[i].is_string()) throw_input_error(name, 0, "annotation " + std::to_string(i) + " is not a string");
        out.push_back(j[i].get<std::string>());
    }
    return out;
}

std::vector<std::string> read_kit_annotations(const std::string& path) {
    return parse_kit_annotations(read_file(path), path);
}

std::string kit_annotations_path_for(const std::string& fke_csv_path) {
    const std::string suffix = "_fke.csv";
    if (fke_csv_path.size() < suffix.size() ||
        fke_csv_path.compare(fke_csv_path.size() - suffix.size(), suffix.size(), suffix) != 0)
        return "";
    return fke_csv_path.substr(0, fke_csv_path.size() - suffix.size()) + "_annotations.json";
}

}  // namespace tv
