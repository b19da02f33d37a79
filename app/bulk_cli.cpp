// bulk_cli.cpp: many motion files in one process (--render-each, --export-each, --contact-sheet).
//
// Previewing a dataset one process per clip pays the start-up for every clip; here one renderer
// context serves every input. Each input is its own request: its files land whole or not at all
// (output_transaction.h), and an input that fails is reported by name while the others go on.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "app/commands.h"
#include "motion/error.h"
#include "motion/export_file.h"
#include "motion/file_io.h"
#include "motion/foot_cleanup.h"
#include "motion/gltf_export.h"
#include "motion/format.h"
#include "motion/import.h"
#include "motion/motion_info.h"
#include "motion/output_transaction.h"
#include "renderer/offscreen.h"

namespace fs = std::filesystem;

namespace tv {
namespace {

using Clock = std::chrono::steady_clock;

std::string each_path(const std::string& pattern, const std::string& name) {
    std::string out = pattern;
    for (size_t at = out.find("{name}"); at != std::string::npos; at = out.find("{name}", at + name.size()))
        out.replace(at, 6, name);
    return out;
}

// One line on a terminal, redrawn: done/total, rate, ETA. Nothing on a pipe but the summary.
class Progress {
public:
    explicit Progress(int total) : total_(total), tty_(::isatty(2) == 1), t0_(Clock::now()) {}
    void step(bool ok) {
        ++done_;
        failed_ += !ok;
        if (!tty_) return;
        const double s = seconds_since(t0_), rate = done_ / std::max(s, 1e-9);
        const int filled = static_cast<int>(20.0 * done_ / total_);
        std::fprintf(stderr, "\r[%s%s] %d/%d  %.1f/s  ETA %s%s", std::string(filled, '#').c_str(),
                     std::string(20 - filled, '.').c_str(), done_, total_, rate,
                     format("%.0f s", (total_ - done_) / std::max(rate, 1e-9)).c_str(),
                     failed_ ? format("  %d failed", failed_).c_str() : "");
        std::fflush(stderr);
    }
    void finish() const {
        const double s = seconds_since(t0_);
        std::fprintf(stderr, "%sbulk: %d input%s in %.2f s (%.1f per second), %d failed\n", tty_ ? "\n" : "", total_,
                     total_ == 1 ? "" : "s", s, total_ / std::max(s, 1e-9), failed_);
    }
    int failed() const { return failed_; }

private:
    int total_, done_ = 0, failed_ = 0;
    bool tty_;
    Clock::time_point t0_;
};

// The request's checks, before any input is read: what bulk mode works with, every output path,
// and that no two inputs would write the same file.
void check_bulk_request(const CliParams& p, const std::vector<std::string>& inputs) {
    if (!p.texts.empty() || !p.interpolate.empty())
        throw InputError("--render-each / --export-each / --contact-sheet: work on --motion files, not --text or --interpolate");
    if (!p.render_path.empty() || !p.export_path.empty() || !p.frames_dir.empty() || !p.video_path.empty())
        throw InputError("--render-each / --export-each / --contact-sheet: give these or --render/--export/--frames/--video, not both");
    if (p.sequence > 0) throw InputError("--sequence: not with --render-each or --contact-sheet");
    if (inputs.empty()) throw InputError("--render-each / --export-each / --contact-sheet: no --motion input");
    check_render_request(p);
    if (!p.render_each.empty() && fs::exists(p.render_each) && !fs::is_directory(p.render_each))
        throw InputError("--render-each: '" + p.render_each + "' exists and is not a directory");
    if (!p.export_each.empty() && p.export_each.find("{name}") == std::string::npos)
        throw InputError("--export-each: '" + p.export_each + "' has no {name} (e.g. out/{name}.glb)");
    if (fs::path(p.export_each).parent_path().string().find("{name}") != std::string::npos)
        throw InputError("--export-each: '" + p.export_each + "': {name} may only stand in the file name, not in a folder");
    if (!p.contact_sheet.empty()) {
        if (file_extension(p.contact_sheet) != ".png")
            throw InputError("--contact-sheet: expected a .png file, got '" + p.contact_sheet + "'");
        check_output_path(p.contact_sheet);
    }
    std::map<std::string, std::string> by_name;
    for (const std::string& in : inputs) {
        const auto [it, fresh] = by_name.emplace(motion_file_label(in), in);
        if (!fresh && (!p.render_each.empty() || !p.export_each.empty()))
            throw InputError("--motion: '" + in + "' and '" + it->second + "' have the same name '" + it->first +
                             "', so their outputs would overwrite each other");
    }
    // No output may replace an input (--export-each in the inputs' own folder with their format).
    std::vector<std::string> outputs = {p.contact_sheet};
    for (const std::string& in : inputs) {
        if (!p.render_each.empty()) outputs.push_back((fs::path(p.render_each) / (motion_file_label(in) + ".png")).string());
        if (!p.export_each.empty()) {
            outputs.push_back(each_path(p.export_each, motion_file_label(in)));
            if (file_extension(outputs.back()) == ".gltf") outputs.push_back(gltf_bin_path(outputs.back()));
        }
    }
    check_outputs_are_not_inputs(outputs, inputs);
}

// The inputs' names as the sheet captions them, minus the prefix all share ("dataset-1_").
std::vector<std::string> caption_names(const std::vector<std::string>& inputs) {
    std::vector<std::string> names;
    for (const std::string& in : inputs) names.push_back(motion_file_label(in));
    drop_shared_prefix(names);
    return names;
}

// The contact sheet: one cell per input in reading order with a dark gap between them, filled as
// the inputs are rendered; a cell stays empty where an input failed.
class ContactSheet {
public:
    static constexpr int kGap = 2;
    // Larger sheets are refused before any work (PNG encoding holds the image twice).
    static constexpr double kMaxBytes = 1024.0 * 1024 * 1024;

    ContactSheet(int cells, int columns_wanted, int cell_w, int cell_h) : cell_w_(cell_w), cell_h_(cell_h) {
        const int fit = std::max(1, 8192 / (cell_w + kGap));  // PNG viewers cope with 8k-pixel rows
        columns_ = columns_wanted > 0 ? columns_wanted : std::min(fit, static_cast<int>(std::ceil(std::sqrt(cells))));
        columns_ = std::max(1, std::min(columns_, cells));
        const int rows = (cells + columns_ - 1) / columns_;
        const double bytes = 3.0 * (columns_ * (cell_w + kGap) - kGap) * (rows * (cell_h + kGap) - kGap);
        if (bytes > kMaxBytes)
            throw InputError(format("--contact-sheet: %d cells of %dx%d in %d columns make a %.0f MB image, more than %.0f MB; "
                                    "give fewer inputs, a smaller --size or more --sheet-columns",
                                    cells, cell_w, cell_h, columns_, bytes / 1048576.0, kMaxBytes / 1048576.0));
        image_.width = columns_ * (cell_w + kGap) - kGap;
        image_.height = rows * (cell_h + kGap) - kGap;
        image_.rgb.assign(static_cast<size_t>(image_.width) * image_.height * 3, 48);
    }
    void place(int index, const Image& cell) {
        const int x0 = index % columns_ * (cell_w_ + kGap), y0 = index / columns_ * (cell_h_ + kGap);
        for (int y = 0; y < cell_h_; ++y)
            std::copy_n(&cell.rgb[static_cast<size_t>(y) * cell_w_ * 3], cell_w_ * 3,
                        &image_.rgb[(static_cast<size_t>(y0 + y) * image_.width + x0) * 3]);
    }
    const Image& image() const { return image_; }

private:
    int cell_w_, cell_h_, columns_ = 1;
    Image image_;
};

// One input: its outputs in one transaction; its cell into the sheet (cell `index`).
void process_input(const std::string& path, int index, const std::string& caption, const CliParams& p,
                   const CliParams& cell_params, HeadlessRenderer* renderer, ContactSheet* sheet) {
    ImportOptions import_options;
    import_options.mapping_path = p.bvh_mapping;
    Motion m = load_motion_file(path, import_options);
    if (p.clean_feet) m = clean_feet(m);
    if (p.info) std::fputs(format_motion_info(m).c_str(), stdout);
    const std::string name = motion_file_label(path);
    OutputTransaction outputs;
    if (!p.render_each.empty()) write_png((fs::path(p.render_each) / (name + ".png")).string(), render_still(*renderer, still_scene({m}, p), p));
    if (!p.export_each.empty())
        export_motions_to_file(each_path(p.export_each, name), {m}, export_options(p));
    Image cell;
    if (sheet) {
        Scene scene = still_scene({m}, cell_params);
        scene.options.caption = caption;
        cell = render_still(*renderer, scene, cell_params);
    }
    outputs.commit();
    if (sheet) sheet->place(index, cell);
}

}  // namespace

std::vector<std::string> expand_motion_inputs(const std::vector<std::string>& args) {
    std::vector<std::string> out;
    for (const std::string& a : args) {
        std::error_code ec;
        if (!fs::is_directory(a, ec)) {
            out.push_back(a);
            continue;
        }
        std::vector<std::string> files;
        for (const auto& entry : fs::directory_iterator(a, ec))
            if (entry.is_regular_file(ec) && is_motion_file_name(entry.path().string())) files.push_back(entry.path().string());
        if (ec) throw InputError("--motion: cannot list the folder '" + a + "': " + ec.message());
        if (files.empty()) throw InputError("--motion: the folder '" + a + "' holds no motion files (.bvh, .npy, _fke.csv)");
        std::sort(files.begin(), files.end());
        out.insert(out.end(), files.begin(), files.end());
    }
    return out;
}

bool wants_bulk(const CliParams& p) { return !p.render_each.empty() || !p.export_each.empty() || !p.contact_sheet.empty(); }

int run_bulk(const CliParams& p) {
    const std::vector<std::string> inputs = expand_motion_inputs(p.motion_files);
    check_bulk_request(p, inputs);
    CliParams cell_params = p;  // the contact sheet's cells: --size, else 320x180
    if (!p.size_given) {
        cell_params.width = 320;
        cell_params.height = 180;
    }
    std::unique_ptr<ContactSheet> sheet;
    if (!p.contact_sheet.empty())
        sheet = std::make_unique<ContactSheet>(static_cast<int>(inputs.size()), p.sheet_columns, cell_params.width,
                                               cell_params.height);
    {
        // The output folders, then the export's checks that need them; a failed check removes
        // the folders it created.
        OutputTransaction folders;
        if (!p.render_each.empty()) create_output_directories(p.render_each);
        if (!p.export_each.empty()) {
            const std::string probe = each_path(p.export_each, "x");
            create_output_directories(fs::absolute(probe).parent_path().string());
            check_export_file_request(probe, export_options(p));
        }
        folders.commit();
    }
    std::unique_ptr<HeadlessRenderer> renderer;
    if (!p.render_each.empty() || sheet) renderer = std::make_unique<HeadlessRenderer>();

    const std::vector<std::string> captions = caption_names(inputs);
    Progress progress(static_cast<int>(inputs.size()));
    bool other_failure = false;
    for (size_t i = 0; i < inputs.size(); ++i) {
        bool ok = true;
        try {
            process_input(inputs[i], static_cast<int>(i), captions[i], p, cell_params, renderer.get(), sheet.get());
        } catch (const InputError& e) {
            std::fprintf(stderr, "%stemos-viz: %s: %s\n", ::isatty(2) ? "\n" : "", inputs[i].c_str(), e.what());
            ok = false;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%stemos-viz: %s: error: %s\n", ::isatty(2) ? "\n" : "", inputs[i].c_str(), e.what());
            ok = false;
            other_failure = true;
        }
        progress.step(ok);
    }
    // A sheet of nothing but failures would only hide the messages.
    if (sheet && progress.failed() < static_cast<int>(inputs.size())) {
        OutputTransaction output;
        write_png(p.contact_sheet, sheet->image());
        output.commit();
    }
    progress.finish();
    if (progress.failed() == 0) return 0;
    std::fprintf(stderr, "temos-viz: %d of %d inputs failed (the others were written)\n", progress.failed(),
                 static_cast<int>(inputs.size()));
    return other_failure ? 1 : 2;
}

}  // namespace tv
