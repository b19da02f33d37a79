// settings.cpp: see settings.h.
#include "app/state/settings.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "motion/file_io.h"

namespace tv {

namespace {

template <typename T>
void read(const nlohmann::json& j, const char* key, T& out) {
    if (!j.contains(key)) return;
    try {
        out = j.at(key).get<T>();
    } catch (const nlohmann::json::exception&) {
        // Wrong type for one field: keep its default, read the rest.
    }
}

}  // namespace

std::string settings_dir() {
    const char* xdg = std::getenv("XDG_CONFIG_HOME");
    if (xdg && *xdg) return std::string(xdg) + "/temos-viz";
    const char* home = std::getenv("HOME");
    return std::string(home && *home ? home : ".") + "/.config/temos-viz";
}

std::string settings_to_json(const GuiSettings& s) {
    nlohmann::json j;
    j["version"] = 1;
    j["request"] = {{"text", s.request.text},       {"duration", s.request.duration_seconds},
                    {"samples", s.request.samples}, {"seed", s.request.seed},
                    {"fact", s.request.fact},       {"mean", s.request.mean}};
    j["layout_row"] = s.layout_row;
    j["follow_root"] = s.follow_root;
    j["show_contacts"] = s.show_contacts;
    j["clean_feet"] = s.clean_feet;
    j["show_trajectory"] = s.show_trajectory;
    j["speed"] = s.speed;
    j["loop"] = s.loop;
    j["interp_a"] = s.interp_a;
    j["interp_b"] = s.interp_b;
    j["interp_a_file"] = s.interp_a_file;
    j["interp_b_file"] = s.interp_b_file;
    j["interp_spherical"] = s.interp_spherical;
    j["interp_shared_eps"] = s.interp_shared_eps;
    j["strip_steps"] = s.strip_steps;
    j["last_dir"] = s.last_dir;
    j["model_dir"] = s.model_dir;
    j["window"] = {s.window_width, s.window_height};
    j["history"] = s.history.to_json();
    return j.dump(2) + "\n";
}

GuiSettings settings_from_json(const std::string& text, std::string* error) {
    GuiSettings s;
    nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
        if (error) *error = "settings.json is not a JSON object; using defaults";
        return s;
    }
    if (j.contains("request") && j["request"].is_object()) {
        nlohmann::json arr = nlohmann::json::array({j["request"]});
        PromptHistory one;
        one.from_json(arr);
        if (one.size() == 1) s.request = one[0];
        else read(j["request"], "text", s.request.text);
    }
    read(j, "layout_row", s.layout_row);
    read(j, "follow_root", s.follow_root);
    read(j, "show_contacts", s.show_contacts);
    read(j, "clean_feet", s.clean_feet);
    read(j, "show_trajectory", s.show_trajectory);
    read(j, "speed", s.speed);
    read(j, "loop", s.loop);
    read(j, "interp_a", s.interp_a);
    read(j, "interp_b", s.interp_b);
    read(j, "interp_a_file", s.interp_a_file);
    read(j, "interp_b_file", s.interp_b_file);
    read(j, "interp_spherical", s.interp_spherical);
    read(j, "interp_shared_eps", s.interp_shared_eps);
    read(j, "strip_steps", s.strip_steps);
    read(j, "last_dir", s.last_dir);
    read(j, "model_dir", s.model_dir);
    if (j.contains("window") && j["window"].is_array() && j["window"].size() == 2 && j["window"][0].is_number_integer() &&
        j["window"][1].is_number_integer()) {
        s.window_width = std::clamp(j["window"][0].get<int>(), 640, 8192);
        s.window_height = std::clamp(j["window"][1].get<int>(), 400, 8192);
    }
    if (j.contains("history")) s.history.from_json(j["history"]);
    s.speed = std::clamp(s.speed, 0.25f, 4.0f);
    s.strip_steps = std::clamp(s.strip_steps, 2, 16);
    s.request.samples = std::clamp(s.request.samples, 1, 16);
    s.request.duration_seconds = std::clamp(s.request.duration_seconds, 0.8, 40.0);
    s.request.fact = std::clamp(s.request.fact, 0.0f, 3.0f);
    return s;
}

GuiSettings load_settings(const std::string& dir, std::string* error) {
    const std::string path = dir + "/settings.json";
    std::ifstream in(path, std::ios::binary);
    if (!in) return GuiSettings{};
    std::ostringstream ss;
    ss << in.rdbuf();
    return settings_from_json(ss.str(), error);
}

void save_settings(const std::string& dir, const GuiSettings& s) {
    std::filesystem::create_directories(dir);
    write_file_atomically(dir + "/settings.json", settings_to_json(s));
}

}  // namespace tv
