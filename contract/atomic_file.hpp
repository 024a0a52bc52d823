#pragma once
// Every file one side writes and the other trusts (result.json, final.extxyz, contacts.csv,
// checkpoints, the orchestrator's job files) is written the same way: to a temporary file of
// its own in the same directory, fsynced, renamed over the target, and the directory fsynced.
// A reader then sees the old file or the whole new one, never a part, and a power cut after
// the rename cannot bring back the old one.
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace jamlab::contract {

// Calls `body` on a stream to the temporary file. Throws std::runtime_error naming the file
// when it cannot be opened, written, synced or renamed; the temporary file is then removed.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& body);
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace jamlab::contract
