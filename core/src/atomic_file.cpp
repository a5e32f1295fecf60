#include "atomic_file.hpp"

#include <brachiate/error.hpp>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace brachiate::detail {

namespace {

std::filesystem::path folder_of(const std::filesystem::path& file) {
  return file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
}

// mkstemp beside the target; the name starts with a dot so a folder listing hides it.
int make_temporary(const std::filesystem::path& file, std::string& name) {
  const auto dir = folder_of(file);
  name = (dir / ("." + file.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0)
    throw IoError(file.string() + ": cannot write a temporary file in " + dir.string() + ": " +
                  std::strerror(errno) + "; the existing file is unchanged");
  return fd;
}

void rename_over(const std::string& temp, const std::filesystem::path& file) {
  if (::rename(temp.c_str(), file.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    throw IoError(file.string() + ": cannot replace it: " + std::strerror(err) +
                  "; the existing file is unchanged");
  }
}

}  // namespace

void write_file_atomically(const std::filesystem::path& file, std::string_view text) {
  std::string tmpl;
  const int fd = make_temporary(file, tmpl);
  auto abort_save = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw IoError(file.string() + ": " + what + ": " + std::strerror(err) +
                  "; the existing file is unchanged");
  };
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      abort_save("writing failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) abort_save("cannot set permissions");
  if (::fsync(fd) != 0) abort_save("flushing to disk failed");
  if (::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    throw IoError(file.string() + ": closing failed; the existing file is unchanged");
  }
  rename_over(tmpl, file);
}

PendingFile::PendingFile(const std::filesystem::path& target) : target_(target) {
  std::string name;
  const int fd = make_temporary(target, name);
  ::fchmod(fd, 0644);
  ::close(fd);
  temp_ = name;
}

PendingFile::~PendingFile() {
  if (!committed_) ::unlink(temp_.c_str());
}

void PendingFile::commit() {
  const int fd = ::open(temp_.c_str(), O_RDONLY);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw IoError(target_.string() + ": flushing to disk failed: " + std::strerror(err) +
                  "; the existing file is unchanged");
  }
  ::close(fd);
  rename_over(temp_.string(), target_);
  committed_ = true;
}

}  // namespace brachiate::detail
