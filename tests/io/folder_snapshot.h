#pragma once
// What the output-protocol tests compare: a folder's whole content, byte for
// byte, and the names beside it (no staging folder or lock file left behind).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace thorlx::test {

/// Every entry under dir: relative path -> content ("(folder)" for a folder).
inline std::map<std::string, std::string> snapshot(const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    std::map<std::string, std::string> files;
    if (!fs::exists(dir)) return files;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        std::string content = "(folder)";
        if (e.is_regular_file()) {
            std::ifstream in(e.path(), std::ios::binary);
            std::stringstream ss;
            ss << in.rdbuf();
            content = ss.str();
        }
        files[fs::relative(e.path(), dir).string()] = content;
    }
    return files;
}

/// The names in `parent`, sorted.
inline std::vector<std::string> siblings(const std::filesystem::path& parent) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(parent)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace thorlx::test
