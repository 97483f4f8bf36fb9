#include "io/library_logs.h"

#include <cstdlib>
#include <opencv2/core/utils/logger.hpp>

namespace facsimile::io {

void quietVideoLibraries() {
  // FFmpeg's own log level, which OpenCV's FFmpeg backend reads when it starts:
  // AV_LOG_QUIET (-8).
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
  if (!std::getenv("OPENCV_LOG_LEVEL")) cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
}

}  // namespace facsimile::io
