#include "apps/demo_video.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "util/parse.hpp"

extern char** environ;

namespace vki::apps {
namespace {

namespace fs = std::filesystem;

constexpr int kFramesPerSecond = 20;

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  for (std::string_view dir : split(path, ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : std::string(dir)) / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

// Runs argv with stdin, stdout and stderr on /dev/null; its exit status, or -1.
int run_quietly(std::vector<std::string> argv) {
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  for (int fd : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO})
    posix_spawn_file_actions_addopen(&actions, fd, "/dev/null", fd == 0 ? O_RDONLY : O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

}  // namespace

std::string encode_video(const std::vector<std::string>& frames, const std::string& out_dir) {
  if (frames.empty()) return "skipped (no frames)";
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) return "skipped (ffmpeg is not on PATH)";
  // The concat demuxer takes exactly this run's frames, whatever else the folder holds.
  const fs::path list = fs::path(out_dir) / ".demo_frames.ffconcat";
  const fs::path video = fs::path(out_dir) / "demo.mp4";
  const fs::path staged = fs::path(out_dir) / ".demo.mp4.tmp.mp4";
  {
    std::ofstream out(list);
    out << "ffconcat version 1.0\n";
    for (const std::string& frame : frames)
      out << "file '" << fs::path(frame).filename().string() << "'\nduration "
          << 1.0 / kFramesPerSecond << "\n";
    out << "file '" << fs::path(frames.back()).filename().string() << "'\n";
    if (!out) return "skipped (cannot write " + list.string() + ")";
  }
  std::string note = "failed (ffmpeg could encode with neither libx264 nor mpeg4)";
  struct Encoder {
    const char *codec, *quality_flag, *quality;
  };
  for (const Encoder& e : {Encoder{"libx264", "-crf", "20"}, Encoder{"mpeg4", "-q:v", "3"}}) {
    const std::string codec = e.codec;
    const int status = run_quietly({ffmpeg,
                                    "-nostdin",
                                    "-y",
                                    "-loglevel",
                                    "error",
                                    "-f",
                                    "concat",
                                    "-safe",
                                    "0",
                                    "-i",
                                    list.string(),
                                    "-vf",
                                    "fps=" + std::to_string(kFramesPerSecond) +
                                        ",pad=ceil(iw/2)*2:ceil(ih/2)*2,format=yuv420p",
                                    "-c:v",
                                    codec,
                                    e.quality_flag,
                                    e.quality,
                                    "-f",
                                    "mp4",
                                    staged.string()});
    std::error_code ec;
    if (status == 0 && fs::file_size(staged, ec) > 0 && !ec) {
      fs::rename(staged, video, ec);
      if (!ec)
        note = video.string() + " (" + codec + ", " + std::to_string(frames.size()) +
               " frames at " + std::to_string(kFramesPerSecond) + " fps)";
      break;
    }
  }
  std::error_code ignored;
  fs::remove(staged, ignored);
  fs::remove(list, ignored);
  return note;
}

}  // namespace vki::apps
