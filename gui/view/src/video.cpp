#include <brachiate/error.hpp>
#include <brachiate/view.hpp>

#include <cmath>
#include <cstdio>
#include <string>

namespace brachiate::view {

namespace {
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
  std::filesystem::create_directories(folder);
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
  // popen runs a shell: the file name goes in single quotes, each ' in it as '\''.
  std::string quoted = "'";
  for (char c : file.string()) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += "'";
  char head[256];
  std::snprintf(head, sizeof head,
                "ffmpeg -loglevel error -y -f rawvideo -pix_fmt rgb24 -s %dx%d -r %g -i - -c:v libx264 "
                "-pix_fmt yuv420p -movflags +faststart ",
                options.width, options.height, fps);
  const std::string cmd = head + quoted;
  FILE* pipe = ::popen(cmd.c_str(), "w");
  if (!pipe) throw IoError(file.string() + ": cannot start ffmpeg (is it installed?)");
  const std::size_t n = frame_total(animation, fps);
  try {
    for (std::size_t f = 0; f < n; ++f) {
      v.set_time(static_cast<double>(f) / fps);
      const Image img = v.render();
      if (std::fwrite(img.rgb.data(), 1, img.rgb.size(), pipe) != img.rgb.size())
        throw IoError(file.string() + ": ffmpeg stopped reading frames");
      if (progress) progress(f + 1, n);  // may throw to cancel
    }
  } catch (...) {
    // Stopped part way (an error, or the caller cancelled): no half-written video is left.
    ::pclose(pipe);
    std::error_code ec;
    std::filesystem::remove(file, ec);
    throw;
  }
  if (::pclose(pipe) != 0) throw IoError(file.string() + ": ffmpeg failed to encode the video");
}

}  // namespace brachiate::view
