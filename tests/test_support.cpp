#include "tests/test_support.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

#include "motion/error.h"

namespace fs = std::filesystem;

namespace tv::test {

static std::string env_dir(const char* name) {
    const char* value = std::getenv(name);
    if (!value || !*value) return "";
    std::error_code ec;
    return fs::is_directory(value, ec) ? std::string(value) : std::string();
}

std::string shared_data_dir() { return env_dir("TEMOS_VIZ_DATA"); }

std::string bandai_data_dir(int n) {
    const std::string root = env_dir("TEMOS_VIZ_UNPACKED");
    if (root.empty()) return "";
    const std::string dir = root + "/Bandai-Namco-Research-Motiondataset-" + std::to_string(n) + "/data";
    std::error_code ec;
    return fs::is_directory(dir, ec) ? dir : std::string();
}

std::vector<std::string> list_files(const std::string& dir, const std::string& extension) {
    std::vector<std::string> files;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec))
        if (entry.path().extension() == extension) files.push_back(entry.path().string());
    std::sort(files.begin(), files.end());
    return files;
}

std::string make_temp_dir(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = info ? std::string(info->test_suite_name()) + "." + info->name() : "global";
    fs::path dir = fs::temp_directory_path() / "temos-viz-tests" / test / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

int run_command(const std::string& command, std::string* output) {
    FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return -1;
    std::array<char, 4096> buffer;
    std::string text;
    size_t n;
    while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0) text.append(buffer.data(), n);
    int status = ::pclose(pipe);
    if (output) *output = text;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string input_error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace tv::test
