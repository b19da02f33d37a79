// file_dialog.h: open/save dialogs drawn with ImGui itself (no GTK/Qt/portal dependency), for
// importing motions and choosing export and snapshot paths.
//
// One modal at a time: open_file()/save_file() arm it, draw() shows it every frame and returns true
// on the frame the user confirmed, with the chosen path in result(). Folders first, then files
// matching the extensions; a path box accepts typed or pasted paths; saving over an existing file
// asks first; the folder is remembered (GuiSettings::last_dir).
#pragma once

#include <string>
#include <vector>

namespace tv {

class FileDialog {
public:
    // `purpose` identifies the request when the dialog returns ("import", "export", "snapshot").
    void open_file(const std::string& purpose, const std::string& title, const std::string& dir,
                   std::vector<std::string> extensions);
    void save_file(const std::string& purpose, const std::string& title, const std::string& dir,
                   const std::string& default_name, std::vector<std::string> extensions);

    // Draws the modal when armed; true once when the user confirmed a path.
    bool draw();
    bool is_open() const { return open_; }
    const std::string& purpose() const { return purpose_; }
    const std::string& result() const { return result_; }
    const std::string& dir() const { return dir_; }

private:
    struct Entry {
        std::string name;
        bool is_dir = false;
        long long size = 0;
    };
    void list_dir();
    bool matches(const std::string& name) const;
    bool accept(const std::string& path);

    bool open_ = false, saving_ = false, just_opened_ = false, confirm_overwrite_ = false;
    std::string purpose_, title_, dir_, result_, error_;
    char name_buf_[512] = {0};
    char dir_buf_[1024] = {0};
    std::vector<std::string> extensions_;
    std::vector<Entry> entries_;
    int selected_ = -1;
};

}  // namespace tv
