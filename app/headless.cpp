// headless.cpp: `temos-viz --headless`: gather motions from files and the model, then write the
// requested outputs. Output paths are checked before any expensive work, so a bad path fails fast.
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/model_commands.h"
#include "motion/error.h"
#include "motion/file_io.h"
#include "motion/foot_cleanup.h"
#include "motion/import.h"
#include "motion/motion_info.h"
#include "motion/output_transaction.h"

namespace tv {
namespace {

std::vector<Motion> gather_motions(const CliParams& params) {
    std::vector<Motion> motions;
    ImportOptions import_options;
    import_options.mapping_path = params.bvh_mapping;
    for (const std::string& path : params.motion_files) motions.push_back(load_motion_file(path, import_options));
    if (!params.texts.empty() || !params.interpolate.empty()) {
        std::vector<Motion> generated = model_commands().generate_motions(params);
        motions.insert(motions.end(), generated.begin(), generated.end());
    }
    if (params.clean_feet)
        for (Motion& m : motions) {
            FootCleanupReport report;
            m = clean_feet(m, {}, &report);
            std::fprintf(stderr, "clean-feet: %s: %d plants, %d leg-frames locked, largest correction %.1f cm\n",
                         m.label.c_str(), report.plants, report.locked_frames, report.max_shift / 10.0);
        }
    return motions;
}

bool wants_render(const CliParams& params) {
    return !params.render_path.empty() || !params.frames_dir.empty() || !params.video_path.empty();
}

}  // namespace

int run_headless(const CliParams& request) {
    if (wants_bulk(request)) return run_bulk(request);
    CliParams params = request;
    params.motion_files = expand_motion_inputs(request.motion_files);
    const bool has_source = !params.motion_files.empty() || !params.texts.empty() || !params.interpolate.empty();
    if (!has_source) throw InputError("--headless: no motion source (give --motion FILE, --text or --interpolate)");
    if (!params.info && params.export_path.empty() && !wants_render(params))
        throw InputError("--headless: nothing to do (give --info, --export FILE or --render FILE)");
    if (!params.export_path.empty()) check_export_request(params);
    if (wants_render(params)) check_render_request(params);
    std::vector<std::string> inputs = params.motion_files;
    inputs.insert(inputs.end(), params.interpolate.begin(), params.interpolate.end());
    check_outputs_are_not_inputs({params.export_path, params.render_path, params.video_path}, inputs);

    const std::vector<Motion> motions = gather_motions(params);
    if (params.info)
        for (const Motion& m : motions) std::fputs(format_motion_info(m).c_str(), stdout);
    // Every file of the request lands together, or none does (output_transaction.h).
    OutputTransaction outputs;
    if (!params.export_path.empty()) export_motions(motions, params);
    if (wants_render(params)) render_motions(motions, params);
    outputs.commit();
    return 0;
}

}  // namespace tv
