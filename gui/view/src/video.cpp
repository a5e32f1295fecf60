#include <brachiate/error.hpp>
#include <brachiate/view.hpp>

#include "atomic_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace brachiate::view {

namespace {
// popen runs a shell: a name goes in single quotes, each ' in it as '\''.
std::string shell_quoted(const std::string& s) {
  std::string quoted = "'";
  for (char c : s) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}
// The last line ffmpeg wrote to its log, cut short: it goes after brachiate's own message.
std::string last_line(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (last.size() > 160) last = last.substr(0, 160) + "...";
  return last;
}
std::optional<Path> path_of(const Scene& scene) {
  const PlanResult r = plan(scene);
  return r.ok() ? r.path : std::nullopt;
}
std::size_t frame_total(const Animation& a, double fps) {
  return static_cast<std::size_t>(std::floor(a.time(a.frames.size() - 1) * fps + 1e-9)) + 1;
}
}  // namespace

void render_png_sequence(const Scene& scene, const Animation& animation, const std::filesystem::path& folder,
                         double fps, const ViewOptions& options, const Progress& progress) {
  if (!(fps > 0)) throw InvalidArgument("render: fps must be positive");
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec || !std::filesystem::is_directory(folder))
    throw IoError(folder.string() + ": cannot make the folder for the frames: " +
                  (ec ? ec.message() : std::string("a file is in the way")));
  SceneView v(scene, path_of(scene), &animation, options);
  const std::size_t n = frame_total(animation, fps);
  for (std::size_t f = 0; f < n; ++f) {
    v.set_time(static_cast<double>(f) / fps);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", f);
    v.render().save_png(folder / name);
    if (progress) progress(f + 1, n);
  }
}

void check_video_size(const ViewOptions& options) {
  if (options.width % 2 || options.height % 2)
    throw InvalidArgument("render: H.264 with yuv420p needs an even width and height, not " +
                          std::to_string(options.width) + "x" + std::to_string(options.height));
}

void render_mp4(const Scene& scene, const Animation& animation, const std::filesystem::path& file, double fps,
                const ViewOptions& options, const Progress& progress) {
  if (!(fps > 0)) throw InvalidArgument("render: fps must be positive");
  check_video_size(options);
  SceneView v(scene, path_of(scene), &animation, options);
  // ffmpeg writes a temporary file beside the target, renamed over it once the video is complete:
  // a failed or cancelled render leaves an existing video as it was. Its messages go to a log
  // whose last line follows brachiate's own.
  detail::PendingFile video(file);
  detail::PendingFile log(std::filesystem::temp_directory_path() / "brachiate-ffmpeg.log");
  char head[256];
  std::snprintf(head, sizeof head,
                "ffmpeg -nostdin -loglevel error -y -f rawvideo -pix_fmt rgb24 -s %dx%d -r %g -i - -c:v libx264 "
                "-pix_fmt yuv420p -movflags +faststart -f mp4 ",
                options.width, options.height, fps);
  const std::string cmd = head + shell_quoted(video.path().string()) + " 2>" + shell_quoted(log.path().string());
  FILE* pipe = ::popen(cmd.c_str(), "w");
  if (!pipe) throw IoError(file.string() + ": cannot start ffmpeg (is it installed?)");
  const auto failed = [&](const std::string& what) {
    const std::string said = last_line(log.path());
    return IoError(file.string() + ": " + what + "; the existing file is unchanged" +
                   (said.empty() ? std::string() : " (ffmpeg: " + said + ")"));
  };
  const std::size_t n = frame_total(animation, fps);
  try {
    for (std::size_t f = 0; f < n; ++f) {
      v.set_time(static_cast<double>(f) / fps);
      const Image img = v.render();
      if (std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe) != img.rgb.size()) {
        ::pclose(pipe);
        pipe = nullptr;
        throw failed("ffmpeg stopped reading frames");
      }
      if (progress) progress(f + 1, n);  // may throw to cancel
    }
  } catch (...) {
    // Stopped part way (an error, or the caller cancelled): the temporary file goes, the target stays.
    if (pipe) ::pclose(pipe);
    throw;
  }
  if (::pclose(pipe) != 0) throw failed("ffmpeg failed to encode the video");
  // At -loglevel error ffmpeg writes only errors, and it can exit 0 after a failed write (a full
  // disk, a file-size limit) with a truncated file: any line in its log is a failure.
  if (!last_line(log.path()).empty()) throw failed("ffmpeg reported an error writing the video");
  video.commit();
}

}  // namespace brachiate::view
