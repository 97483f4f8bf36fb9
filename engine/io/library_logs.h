// What OpenCV and the FFmpeg inside it print on their own: a damaged video made them
// print 6-12 lines before the one line of ours that says what is wrong. A command
// line tool reports its errors itself, so it silences them; a program that wants
// their diagnostics sets OPENCV_LOG_LEVEL / OPENCV_FFMPEG_LOGLEVEL, which are left
// as they are.
#pragma once

namespace facsimile::io {

// Call once, before the first video or image is opened.
void quietVideoLibraries();

}  // namespace facsimile::io
