#pragma once
// Writes a whole file so that readers see the old content or the new, never a part.
#include <filesystem>
#include <string_view>

namespace brachiate::detail {

// Temporary file beside the target, written, fsynced, renamed over it. Throws IoError naming the
// file and saying that the existing one is unchanged.
void write_file_atomically(const std::filesystem::path& file, std::string_view bytes);

// For a writer that needs a file name of its own (ffmpeg): a temporary file beside `target`
// (same folder, so the rename is atomic). commit() syncs it and renames it over the target; if
// it is never committed, the destructor removes it and the target is untouched.
class PendingFile {
 public:
  explicit PendingFile(const std::filesystem::path& target);  // throws IoError
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile();

  const std::filesystem::path& path() const { return temp_; }
  void commit();  // throws IoError ("the existing file is unchanged")

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

}  // namespace brachiate::detail
