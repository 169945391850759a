// Atomic file output: write to a temporary file in the target's folder, then rename it over the target,
// so readers never see a half-written file and a failure leaves any existing file untouched.
#pragma once
#include <string>

namespace aiw {

// Throws aiw::Error(Output) naming `path` when the folder does not exist or the write or rename fails.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace aiw
