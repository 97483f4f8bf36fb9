// Where the viewer's panels lie in its window, as a pure function of the window's
// size and the video's: the video with its overlays and the 3D face side by side
// along the top, the AU curves under them, the controls in a column on the right.
// The viewer draws by it, and the window test reads the same rectangles out of a
// screenshot, so neither guesses where the other put things.
#pragma once

namespace facsimile::app::view {

struct Rect {
  int x = 0, y = 0, width = 0, height = 0;
  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0; }
};

struct ViewLayout {
  Rect controls;      // playback, overlays, the face's mode and camera, AU sliders
  Rect videoCaption;  // a line of text above the video (frame number, tracking state)
  Rect videoBox;      // the space the video is fitted into
  Rect video;         // the frame, scaled to fit videoBox with its aspect kept, centred
  Rect faceCaption;
  Rect face;    // the 3D face, rendered at exactly this size
  Rect curves;  // the AU intensity curves so far
};

// The smallest window the layout fits in (InputError below it: see checkWindowSize).
inline constexpr int kMinWindowWidth = 720;
inline constexpr int kMinWindowHeight = 420;

// Throws InputError naming `option` unless width x height is at least the minimum.
void checkWindowSize(int width, int height, const char* option);

// The layout of a width x height window (at least the minimum) showing a
// videoWidth x videoHeight video (both at least 1).
ViewLayout layoutView(int width, int height, int videoWidth, int videoHeight);

}  // namespace facsimile::app::view
