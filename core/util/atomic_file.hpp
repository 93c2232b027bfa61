#pragma once
// Writes that never leave a half-written file behind: the data goes to a temporary file
// in the same directory, is flushed to disk, and is renamed over the target.
#include <string>

namespace rotorlab {

void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace rotorlab
