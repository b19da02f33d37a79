// file_dialog.cpp: see file_dialog.h.
#include "app/gui/file_dialog.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <imgui.h>

#include "motion/file_io.h"

namespace fs = std::filesystem;

namespace tv {

namespace {

std::string human_size(long long bytes) {
    char buf[32];
    if (bytes < 1024) std::snprintf(buf, sizeof buf, "%lld B", bytes);
    else if (bytes < 1024 * 1024) std::snprintf(buf, sizeof buf, "%.1f KB", bytes / 1024.0);
    else std::snprintf(buf, sizeof buf, "%.1f MB", bytes / (1024.0 * 1024.0));
    return buf;
}

std::string usable_dir(const std::string& dir) {
    std::error_code ec;
    if (!dir.empty() && fs::is_directory(dir, ec)) return fs::absolute(dir, ec).lexically_normal().string();
    return fs::current_path(ec).string();
}

void copy_to(char* buf, size_t size, const std::string& s) {
    std::snprintf(buf, size, "%s", s.c_str());
}

}  // namespace

void FileDialog::open_file(const std::string& purpose, const std::string& title, const std::string& dir,
                           std::vector<std::string> extensions) {
    purpose_ = purpose;
    title_ = title;
    saving_ = false;
    extensions_ = std::move(extensions);
    dir_ = usable_dir(dir);
    name_buf_[0] = 0;
    open_ = just_opened_ = true;
    confirm_overwrite_ = false;
    error_.clear();
    list_dir();
}

void FileDialog::save_file(const std::string& purpose, const std::string& title, const std::string& dir,
                           const std::string& default_name, std::vector<std::string> extensions) {
    open_file(purpose, title, dir, std::move(extensions));
    saving_ = true;
    copy_to(name_buf_, sizeof name_buf_, default_name);
}

bool FileDialog::matches(const std::string& name) const {
    if (extensions_.empty()) return true;
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    for (const std::string& e : extensions_)
        if (lower.size() >= e.size() && lower.compare(lower.size() - e.size(), e.size(), e) == 0) return true;
    return false;
}

void FileDialog::list_dir() {
    entries_.clear();
    selected_ = -1;
    copy_to(dir_buf_, sizeof dir_buf_, dir_);
    std::error_code ec;
    for (fs::directory_iterator it(dir_, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
         it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.empty() || name[0] == '.') continue;  // hidden files, as file managers do by default
        std::error_code e2;
        const bool is_dir = it->is_directory(e2);
        if (!is_dir && !matches(name)) continue;
        Entry entry{name, is_dir, is_dir ? 0 : static_cast<long long>(it->file_size(e2))};
        entries_.push_back(entry);
    }
    if (ec) error_ = "cannot list " + dir_ + ": " + ec.message();
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
        if (a.is_dir != b.is_dir) return a.is_dir;
        return a.name < b.name;
    });
}

bool FileDialog::accept(const std::string& path) {
    std::error_code ec;
    if (saving_) {
        std::string p = path;
        if (!extensions_.empty() && !matches(p)) p += extensions_[0];
        try {
            check_output_path(p);
        } catch (const std::exception& e) {
            error_ = e.what();
            return false;
        }
        if (fs::exists(p, ec) && !confirm_overwrite_) {
            confirm_overwrite_ = true;
            result_ = p;
            return false;
        }
        result_ = p;
    } else {
        if (!fs::is_regular_file(path, ec)) {
            error_ = "not a file: " + path;
            return false;
        }
        result_ = path;
    }
    open_ = false;
    return true;
}

bool FileDialog::draw() {
    if (!open_) return false;
    bool confirmed = false;
    const std::string id = title_ + "###file_dialog";
    if (just_opened_) {
        ImGui::OpenPopup(id.c_str());
        just_opened_ = false;
    }
    const ImGuiViewport* vp = ImGui::GetMainViewport();
    ImGui::SetNextWindowPos(ImVec2(vp->WorkPos.x + vp->WorkSize.x * 0.5f, vp->WorkPos.y + vp->WorkSize.y * 0.5f),
                            ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(720.0f, vp->WorkSize.x - 40), std::min(480.0f, vp->WorkSize.y - 40)),
                             ImGuiCond_Appearing);
    bool keep = true;
    if (!ImGui::BeginPopupModal(id.c_str(), &keep)) {
        open_ = keep && open_;
        return false;
    }
    // Path bar: parent button and an editable folder.
    if (ImGui::Button("Up")) {
        dir_ = fs::path(dir_).parent_path().string();
        if (dir_.empty()) dir_ = "/";
        list_dir();
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::InputText("##dir", dir_buf_, sizeof dir_buf_, ImGuiInputTextFlags_EnterReturnsTrue)) {
        std::error_code ec;
        if (fs::is_directory(dir_buf_, ec)) {
            dir_ = usable_dir(dir_buf_);
            error_.clear();
            list_dir();
        } else if (!saving_ && fs::is_regular_file(dir_buf_, ec)) {
            confirmed = accept(dir_buf_);
        } else {
            error_ = std::string("no such folder: ") + dir_buf_;
        }
    }
    const float footer = ImGui::GetFrameHeightWithSpacing() * (saving_ ? 3.0f : 2.0f) + 6;
    if (ImGui::BeginChild("##entries", ImVec2(0, -footer), true)) {
        if (entries_.empty()) ImGui::TextDisabled("(no folders or matching files here)");
        for (int i = 0; i < static_cast<int>(entries_.size()) && !confirmed; ++i) {
            const Entry& e = entries_[static_cast<size_t>(i)];
            const std::string label = (e.is_dir ? "[dir]  " : "       ") + e.name;
            if (ImGui::Selectable(label.c_str(), selected_ == i, ImGuiSelectableFlags_AllowDoubleClick)) {
                selected_ = i;
                if (!e.is_dir && saving_) copy_to(name_buf_, sizeof name_buf_, e.name);
                if (ImGui::IsMouseDoubleClicked(0)) {
                    if (e.is_dir) {
                        dir_ = (fs::path(dir_) / e.name).string();
                        list_dir();
                        break;
                    }
                    confirmed = accept((fs::path(dir_) / e.name).string());
                }
            }
            if (!e.is_dir) {
                ImGui::SameLine(ImGui::GetWindowContentRegionMax().x - 80);
                ImGui::TextDisabled("%s", human_size(e.size).c_str());
            }
        }
    }
    ImGui::EndChild();
    if (saving_) {
        ImGui::SetNextItemWidth(-1);
        if (ImGui::InputText("##name", name_buf_, sizeof name_buf_, ImGuiInputTextFlags_EnterReturnsTrue))
            confirmed = accept((fs::path(dir_) / name_buf_).string());
    }
    if (!error_.empty()) ImGui::TextColored(ImVec4(0.85f, 0.2f, 0.2f, 1), "%s", error_.c_str());
    else if (confirm_overwrite_) ImGui::TextColored(ImVec4(0.85f, 0.5f, 0.1f, 1), "%s exists: press Save again to replace it", result_.c_str());
    else {
        std::string filter;
        for (const std::string& e : extensions_) filter += (filter.empty() ? "" : " ") + e;
        ImGui::TextDisabled("%s", filter.empty() ? "all files" : ("files: " + filter).c_str());
    }
    const bool can_ok = saving_ ? name_buf_[0] != 0 : (selected_ >= 0 && !entries_[static_cast<size_t>(selected_)].is_dir);
    ImGui::BeginDisabled(!can_ok);
    if (ImGui::Button(saving_ ? "Save" : "Open", ImVec2(100, 0)) && !confirmed) {
        confirmed = saving_ ? accept((fs::path(dir_) / name_buf_).string())
                            : accept((fs::path(dir_) / entries_[static_cast<size_t>(selected_)].name).string());
    }
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) open_ = false;
    if (!open_) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    if (!keep) open_ = false;
    return confirmed;
}

}  // namespace tv
