#include "io/library_logs.h"

#include <cstdlib>
#include <opencv2/core/utils/logger.hpp>
#include <string>

extern "C" {
#include <libavutil/log.h>
}

namespace facsimile::io {

void quietVideoLibraries() {
  // FFmpeg's log level, which OpenCV's FFmpeg backend reads when it starts, AV_LOG_QUIET
  // (-8) unless the user set one; and the same for the videos facsimile writes through
  // FFmpeg itself (io/h264_writer.h).
  const char* given = std::getenv("OPENCV_FFMPEG_LOGLEVEL");
  if (!given) ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/1);
  if (!given || std::string(given) == "-8") av_log_set_level(AV_LOG_QUIET);
  if (!std::getenv("OPENCV_LOG_LEVEL")) cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
}

}  // namespace facsimile::io
