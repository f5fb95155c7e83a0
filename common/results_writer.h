#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fdem {

/// Writes `content` to `path` so that a reader never sees a partial file: the text goes to a
/// temporary file in the same directory, is flushed to disk, and is then renamed over `path`
/// (rename is atomic on POSIX file systems). A run killed half way leaves either the old file or
/// none, never a truncated one. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// summary.json and friends: pretty-printed JSON, written atomically.
void write_json_atomically(const std::filesystem::path& path, const nlohmann::json& document);

} // namespace fdem
