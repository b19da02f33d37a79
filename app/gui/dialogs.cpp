// dialogs.cpp: the window's file dialogs and what their results do (see panels.h).
#include <cctype>
#include <filesystem>

#include "app/gui/panels.h"

namespace tv {
namespace {

// A file name from the last prompt ("a_person_walks_forward.glb").
std::string default_file_name(const GuiState& s, const std::string& ext) {
    std::string base = s.last_generated_text.empty() ? "temos-viz" : normalise_prompt(s.last_generated_text);
    for (char& c : base)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    if (base.size() > 40) base.resize(40);
    return base + ext;
}

}  // namespace

const std::vector<std::string> kMotionFileTypes = {".bvh", ".npy", "_fke.csv"};

void open_import_dialog(GuiState& s) { s.dialog.open_file("import", "Import a motion", s.settings.last_dir, kMotionFileTypes); }

void open_export_dialog(GuiState& s) {
    s.dialog.save_file("export", "Export selected samples", s.settings.last_dir, default_file_name(s, ".glb"),
                       {".glb", ".gltf", ".bvh", ".npy"});
}

void open_snapshot_dialog(GuiState& s) {
    s.dialog.save_file("snapshot", "Save a PNG snapshot of the viewport", s.settings.last_dir, default_file_name(s, ".png"), {".png"});
}

void open_model_dialog(GuiState& s) {
    const std::string& dir = s.session.model().dir;
    s.dialog.open_file("model", "Load a model bundle (choose its config.json)", dir.empty() ? s.settings.last_dir : dir, {"config.json"});
}

void export_selected(GuiState& s, const std::string& path) {
    std::vector<Motion> motions;
    for (int i : s.session.samples().selected_indices()) motions.push_back(s.shown_motion(s.session.samples()[i].motion));
    s.session.export_motions(path, std::move(motions));
}

void save_snapshot(GuiState& s, const std::string& path) {
    try {
        write_png(path, s.view.target.read());
        s.set_info("snapshot saved to " + path);
    } catch (const std::exception& e) {
        s.set_error(e.what());
    }
}

void handle_dialog(GuiState& s) {
    if (!s.dialog.draw()) return;
    s.settings.last_dir = s.dialog.dir();
    const std::string& path = s.dialog.result();
    const std::string& purpose = s.dialog.purpose();
    if (purpose == "import") s.session.import_motion(path);
    else if (purpose == "export") export_selected(s, path);
    else if (purpose == "snapshot") save_snapshot(s, path);
    else if (purpose == "model") s.session.load_model(std::filesystem::path(path).parent_path().string());
    else if (purpose == "interp_a") s.interp.a = {true, path};
    else if (purpose == "interp_b") s.interp.b = {true, path};
}

}  // namespace tv
