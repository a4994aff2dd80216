// The demo's MP4: when `ffmpeg` is on PATH, the frames of this run (and only those: the folder may
// hold older ones) are encoded into <out>/demo.mp4, with libx264 or, failing that, mpeg4.
#pragma once

#include <string>
#include <vector>

namespace vki::apps {

// Returns the line for the report: the MP4's path and codec, or why there is none. Never throws
// for a missing or failing ffmpeg: the frames are the demo's result, the video a convenience.
std::string encode_video(const std::vector<std::string>& frames, const std::string& out_dir);

}  // namespace vki::apps
