#include "synth/synth_video.h"

#include <filesystem>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/image.h"
#include "io/frame_source.h"

namespace facsimile::synth {

SynthVideo writeSynthVideo(const std::string& framesFolder, const std::string& path, double fps) {
  io::FrameSource source(framesFolder);
  cv::Mat colour;
  ImageF gray;
  if (!source.read(colour, gray)) throw InputError("'" + framesFolder + "': no frames to write into '" + path + "'");
  cv::VideoWriter writer;
  SynthVideo video{path, "H.264"};
  if (!writer.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, colour.size())) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
    video.codec = "MPEG-4 Part 2";
    if (!writer.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps, colour.size()))
      throw InputError("'" + path + "': OpenCV can write neither an H.264 nor an MPEG-4 video here");
  }
  do writer.write(colour);
  while (source.read(colour, gray));
  writer.release();
  return video;
}

}  // namespace facsimile::synth
