#pragma once
// Writes a whole file so that readers see the old content or the new, never a part.
#include <filesystem>
#include <string_view>

namespace brachiate::detail {

// Temporary file beside the target, written, fsynced, renamed over it. Throws IoError naming the
// file and saying that the existing one is unchanged.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

}  // namespace brachiate::detail
