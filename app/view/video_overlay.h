// The video panel's picture: the frame with what the tracker sees drawn over it —
// the flow of the last step as the Middlebury colour coding (flow/flow_color.h)
// blended over the frame, or as arrows on a grid, and the six tracked regions'
// outlines — scaled to the panel's size as RGBA for the GPU to copy.
#pragma once

#include <opencv2/core.hpp>

#include "core/image_rgba.h"
#include "flow/types.h"
#include "motion/face_regions.h"

namespace facsimile::app::view {

enum class FlowOverlay { None, Colour, Arrows };

struct OverlayOptions {
  FlowOverlay flow = FlowOverlay::Colour;
  bool regions = true;
  // px of flow a frame at full colour saturation. Fixed rather than the field's own
  // largest (flowToColor's 0), which blows a still face's sub-pixel noise up into
  // full colour; a face's features move up to a few px a frame.
  float flowScale = 3.0f;
  int arrowSpacing = 14;   // px of the frame between arrows
  float arrowGain = 3.0f;  // arrows drawn this many times the flow's length
};

// `colour` (8-bit BGR) with `flow` (null: none) and `regions` (null: none) drawn as
// `options` say, at the frame's own resolution, then scaled to width x height into
// `out` (its storage reused when the size is unchanged).
void drawVideoPanel(const cv::Mat& colour, const flow::FlowField* flow, const motion::FaceRegions* regions,
                    const OverlayOptions& options, int width, int height, ImageRGBA& out);

}  // namespace facsimile::app::view
