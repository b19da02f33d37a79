// export_cli.cpp: `--export FILE` (the formats: motion/export_file.h) and its summary lines.
// check_export_request runs before any motion is generated or loaded, so a bad extension, flag
// combination or output path fails at once (exit 2) and nothing is written.
#include <algorithm>
#include <cstdio>
#include <string>

#include "app/commands.h"
#include "motion/export_file.h"
#include "motion/file_io.h"
#include "motion/motion.h"

namespace tv {

ExportFileOptions export_options(const CliParams& params) {
    return ExportFileOptions{params.export_features, params.exact, params.fps_out};
}

namespace {

void print_fk_summary(const std::string& path, size_t motions, const std::vector<FkError>& errors, bool exact) {
    double mean = 0.0, max = 0.0;
    for (const FkError& e : errors) {
        mean += e.mean / static_cast<double>(errors.size());
        max = std::max(max, e.max);
    }
    std::fprintf(stderr, "temos-viz: wrote %s: %zu motion%s; FK error of the solved rotations%s: mean %.3f cm, max %.3f cm%s\n",
                 path.c_str(), motions, motions == 1 ? "" : "s", exact ? " (exact mode)" : "", 100.0 * mean, 100.0 * max,
                 // Rotations on a fixed skeleton cannot follow bones whose length changes over time.
                 !exact && max > 0.02 ? " (bone lengths vary over the motion; --exact reproduces the positions)" : "");
}

}  // namespace

void check_export_request(const CliParams& params) { check_export_file_request(params.export_path, export_options(params)); }

void export_motions(const std::vector<Motion>& motions, const CliParams& params) {
    const std::string& path = params.export_path;
    const ExportFileReport r = export_motions_to_file(path, motions, export_options(params));
    if (file_extension(path) == ".npy") {
        std::string shape;
        for (size_t d : r.npy_shape) shape += (shape.empty() ? "" : ",") + std::to_string(d);
        std::fprintf(stderr, "temos-viz: wrote %s: %s [%s], %s at %g fps, TEMOS frame\n", path.c_str(),
                     params.export_features ? "float32" : "float64", shape.c_str(),
                     params.export_features ? "unnormalised features" : "joints",
                     params.export_features ? kTemosFps : kKitFps);
    } else if (file_extension(path) == ".bvh") {
        for (size_t i = 0; i < r.files.size(); ++i) print_fk_summary(r.files[i], 1, {r.per_motion[i]}, params.exact);
    } else {
        print_fk_summary(path, motions.size(), r.per_motion, params.exact);
    }
}

}  // namespace tv
