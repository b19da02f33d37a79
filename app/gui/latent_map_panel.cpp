// latent_map_panel.cpp: the latent map (see panels.h): a PCA of the reference sentences, the
// samples on screen and the interpolation ends, with the interpolation path; hovering names a
// point, a click decodes it (or the latent under the mouse).
#include <algorithm>
#include <cmath>

#include "app/gui/panels.h"
#include "app/gui/widgets.h"
#include "model/latent_interpolation.h"
#include "motion/format.h"

namespace tv {
namespace {

struct MapPoint {
    float x, y;
    ImU32 colour;
    float radius;
    std::string text;
    const Latent* z;
};

// What the map is fitted on; the interpolation ends count once encoded.
int map_contents_version(GuiState& s) {
    return s.session.samples().version() + 100000 * s.session.interpolation_cache().encodings();
}

void refit(GuiState& s) {
    std::vector<Latent> pts;
    for (const ReferencePoint& r : s.session.model().references) pts.push_back(r.mu);
    for (const Sample& m : s.session.samples().all())
        if (!m.latent.empty()) pts.push_back(m.latent);
    const InterpolationCache& cache = s.session.interpolation_cache();
    if (const LatentGaussian* ea = cache.find_encoding(s.interp.a.endpoint())) pts.push_back(ea->mu);
    if (const LatentGaussian* eb = cache.find_encoding(s.interp.b.endpoint())) pts.push_back(eb->mu);
    const size_t dim = pts.empty() ? 0 : pts.front().size();
    pts.erase(std::remove_if(pts.begin(), pts.end(), [&](const Latent& p) { return p.size() != dim; }), pts.end());
    s.map.pca = fit_pca2(pts);
    s.map.fitted_for = map_contents_version(s);
}

std::vector<MapPoint> map_points(GuiState& s) {
    const Pca2& pca = s.map.pca;
    std::vector<MapPoint> pts;
    for (const ReferencePoint& r : s.session.model().references) {
        float x, y;
        project_pca2(pca, r.mu, &x, &y);
        pts.push_back({x, y, IM_COL32(150, 155, 165, 200), 3.0f, r.text, &r.mu});
    }
    const std::vector<Sample>& samples = s.session.samples().all();
    for (size_t i = 0; i < samples.size(); ++i) {
        const Sample& m = samples[i];
        if (m.latent.size() != pca.mean.size()) continue;
        float x, y;
        project_pca2(pca, m.latent, &x, &y);
        const std::string t = m.motion.label + "  " + (m.motion.provenance.text.empty() ? m.motion.provenance.source : m.motion.provenance.text);
        pts.push_back({x, y, ImGui::ColorConvertFloat4ToU32(to_imvec(palette_color(static_cast<int>(i)))), 5.0f, t, &m.latent});
    }
    return pts;
}

// The interpolation path between the two encoded ends (means), 24 segments, in map coordinates.
std::vector<std::pair<float, float>> interpolation_path(GuiState& s) {
    std::vector<std::pair<float, float>> path;
    const InterpolationCache& cache = s.session.interpolation_cache();
    const LatentGaussian* ea = cache.find_encoding(s.interp.a.endpoint());
    const LatentGaussian* eb = cache.find_encoding(s.interp.b.endpoint());
    const Pca2& pca = s.map.pca;
    if (!ea || !eb || ea->mu.size() != pca.mean.size() || eb->mu.size() != pca.mean.size()) return path;
    for (int i = 0; i <= 24; ++i) {
        const Latent z = interpolate_latent(ea->mu, eb->mu, i / 24.0, s.interp.spherical);
        float x, y;
        project_pca2(pca, z, &x, &y);
        path.push_back({x, y});
    }
    return path;
}

// Map coordinates <-> screen, one scale on both axes so distances stay honest.
struct MapFrame {
    ImVec2 origin, size;
    float cx = 0, cy = 0, scale = 1;
    ImVec2 to_screen(float x, float y) const {
        return ImVec2(origin.x + size.x * 0.5f + (x - cx) * scale, origin.y + size.y * 0.5f - (y - cy) * scale);
    }
    void to_map(ImVec2 p, float* x, float* y) const {
        *x = cx + (p.x - origin.x - size.x * 0.5f) / scale;
        *y = cy - (p.y - origin.y - size.y * 0.5f) / scale;
    }
};

MapFrame fit_frame(const ImVec2& origin, const ImVec2& size, const std::vector<MapPoint>& pts,
                   const std::vector<std::pair<float, float>>& path) {
    float minx = 1e30f, maxx = -1e30f, miny = 1e30f, maxy = -1e30f;
    auto extend = [&](float x, float y) {
        minx = std::min(minx, x);
        maxx = std::max(maxx, x);
        miny = std::min(miny, y);
        maxy = std::max(maxy, y);
    };
    for (const MapPoint& p : pts) extend(p.x, p.y);
    for (const auto& [x, y] : path) extend(x, y);
    const float pad = 14;
    MapFrame f;
    f.origin = origin;
    f.size = size;
    f.scale = std::min((size.x - 2 * pad) / std::max(maxx - minx, 1e-6f), (size.y - 2 * pad) / std::max(maxy - miny, 1e-6f));
    f.cx = (minx + maxx) * 0.5f;
    f.cy = (miny + maxy) * 0.5f;
    return f;
}

void draw_path(GuiState& s, ImDrawList* dl, const MapFrame& f, const std::vector<std::pair<float, float>>& path_xy) {
    std::vector<ImVec2> path;
    for (const auto& [x, y] : path_xy) path.push_back(f.to_screen(x, y));
    if (path.size() < 2) return;
    const ImU32 blue = IM_COL32(110, 160, 235, 255);
    dl->AddPolyline(path.data(), static_cast<int>(path.size()), IM_COL32(110, 160, 235, 200), 0, 2.0f);
    dl->AddText(ImVec2(path.front().x + 4, path.front().y - 14), blue, "A");
    dl->AddText(ImVec2(path.back().x + 4, path.back().y - 14), blue, "B");
    const size_t k = static_cast<size_t>(std::lround(s.interp.alpha * 24));
    dl->AddCircle(path[std::min(k, path.size() - 1)], 6, blue, 12, 2.0f);
}

// Draws the points; returns the one under the mouse (-1: none) while the map is hovered.
int draw_points(ImDrawList* dl, const MapFrame& f, const std::vector<MapPoint>& pts, bool hovered) {
    int hovered_pt = -1;
    float best = 8.0f * 8.0f;
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    for (int i = 0; i < static_cast<int>(pts.size()); ++i) {
        const ImVec2 p = f.to_screen(pts[i].x, pts[i].y);
        dl->AddCircleFilled(p, pts[i].radius, pts[i].colour, 12);
        const float d = (p.x - mouse.x) * (p.x - mouse.x) + (p.y - mouse.y) * (p.y - mouse.y);
        if (hovered && d < best) {
            best = d;
            hovered_pt = i;
        }
    }
    return hovered_pt;
}

void handle_click(GuiState& s, ImDrawList* dl, const MapFrame& f, const std::vector<MapPoint>& pts, int hovered_pt) {
    const int frames = static_cast<int>(std::lround(s.prompt.duration_seconds * kTemosFps));
    if (hovered_pt >= 0) {
        const ImVec2 p = f.to_screen(pts[hovered_pt].x, pts[hovered_pt].y);
        dl->AddCircle(p, pts[hovered_pt].radius + 3, IM_COL32(255, 255, 255, 230), 12, 1.5f);
        ImGui::SetTooltip("%s\nclick: decode this latent", pts[hovered_pt].text.c_str());
    } else {
        ImGui::SetTooltip("click: decode the latent at this point of the plane");
    }
    if (!ImGui::IsMouseClicked(0) || frames < 1 || frames > kTemosMaxFrames) return;
    if (hovered_pt >= 0) {
        s.session.decode_latent(*pts[hovered_pt].z, "map: " + pts[hovered_pt].text, frames);
    } else {
        float x, y;
        f.to_map(ImGui::GetIO().MousePos, &x, &y);
        s.session.decode_latent(unproject_pca2(s.map.pca, x, y), format("map (%.2f, %.2f)", x, y), frames);
    }
}

}  // namespace

void draw_latent_map(GuiState& s) {
    if (!s.session.model().ready) {
        ImGui::TextDisabled("The latent map appears once a model is loaded.");
        return;
    }
    if (s.map.fitted_for != map_contents_version(s)) refit(s);
    if (!s.map.pca.valid()) {
        ImGui::TextDisabled("Not enough latents to project yet.");
        return;
    }
    ImVec2 size = ImGui::GetContentRegionAvail();
    size.y = std::max(size.y - ImGui::GetTextLineHeightWithSpacing(), 60.0f);
    const ImVec2 o = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##map", size);
    const bool hovered = ImGui::IsItemHovered();
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(o, ImVec2(o.x + size.x, o.y + size.y), IM_COL32(24, 25, 28, 255), 4);

    const std::vector<MapPoint> pts = map_points(s);
    const std::vector<std::pair<float, float>> path = interpolation_path(s);
    const MapFrame frame = fit_frame(o, size, pts, path);
    draw_path(s, dl, frame, path);
    const int hovered_pt = draw_points(dl, frame, pts, hovered);
    if (hovered) handle_click(s, dl, frame, pts, hovered_pt);

    const Pca2& pca = s.map.pca;
    const float explained = pca.total_variance > 0 ? 100.0f * (pca.variance[0] + pca.variance[1]) / pca.total_variance : 0;
    ImGui::TextDisabled("PCA of %d latents (%.0f%% of variance)", static_cast<int>(pts.size()), explained);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("grey: %s\ncoloured: the samples on screen\nblue line: the interpolation path A-B",
                          s.session.model().references_from_bundle ? "the training phrasings, one per action" : "typical KIT-ML sentences");
}

}  // namespace tv
