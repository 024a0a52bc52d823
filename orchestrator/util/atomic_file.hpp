#pragma once
#include <filesystem>
#include <string_view>

namespace jamlab::orch {

// Writes to a temporary file in the same directory, fsyncs, then renames: a reader sees the
// old file or the whole new one, never a part.
void write_file_atomically(const std::filesystem::path& file, std::string_view content);

}  // namespace jamlab::orch
