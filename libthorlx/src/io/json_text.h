#pragma once
// Reading a JSON input strictly: a syntax error (ill-formed UTF-8 included)
// names the file and line; a key given twice in one object is an error naming
// the key, its path and the line of the second one (nlohmann keeps the last
// silently, against what the documents say: one value per field).

#include <string>

#include <nlohmann/json.hpp>

namespace thorlx::io {

/// Parses `text`, the content of `file` (named in errors). @throws thorlx::Error.
nlohmann::json parseJsonText(const std::string& text, const std::string& file);

/// Reads and parses `path`. @throws thorlx::Error naming it.
nlohmann::json readJsonFile(const std::string& path, const std::string& what);

}  // namespace thorlx::io
