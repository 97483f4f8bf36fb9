// A synthetic sequence's frames (synth/synth_folder.h's frames/) as one video file,
// the form a webcam's recording takes: H.264 where OpenCV's FFmpeg can write it
// (libx264 on Debian), else MPEG-4 Part 2. `bench track` reads its sequences from
// such a file, so that the decode it measures at 1080p is a video's (a 1080p grey
// PNG costs two to three times an H.264 frame to decode, a cost no camera has).
#pragma once

#include <string>

namespace facsimile::synth {

struct SynthVideo {
  std::string path;   // the file written
  std::string codec;  // "H.264" or "MPEG-4 Part 2"
};

// Every frame of `framesFolder` into `path` (an .mp4) at `fps`: InputError naming
// the file when neither encoder opens or a frame cannot be read.
SynthVideo writeSynthVideo(const std::string& framesFolder, const std::string& path, double fps);

}  // namespace facsimile::synth
