#pragma once
// Readers must never see half a file: a run killed mid-write leaves only PATH.tmp behind.
#include <functional>
#include <ostream>
#include <string>

namespace jamlab::measure {

// Calls `body` on a stream to PATH.tmp, then renames it to PATH. Throws std::runtime_error
// naming the file when it cannot be opened, written or renamed.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& body);

}  // namespace jamlab::measure
