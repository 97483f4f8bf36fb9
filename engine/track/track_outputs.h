// The files `facsimile track` writes into its output folder, as the run's sinks
// (track/track_sink.h), in the order they are written and finished:
//   params.csv, actions.csv, aus.csv   a row set per frame (track/sinks/csv_sink.h)
//   aus.png           the AU curves, from aus.csv as written (track/sinks/au_plot_sink.h)
//   regions.json      every region's outline in every frame (track/sinks/regions_json_sink.h)
//   overlay.mp4       the input with the regions drawn  } track/sinks/video_sink.h;
//   face.mp4          the textured 3D face              } .avi where OpenCV has no
//   side_by_side.mp4  input | overlay | 3D face         } mp4 encoder
//   animation.glb     the face, its morph targets keyed every frame (track/sinks/gltf_sink.h)
// A run that stops part-way leaves every file complete up to the last frame done.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "track/face_animator.h"
#include "track/track_sink.h"

namespace facsimile::track {

// Creates `folder` if needed and opens every file; InputError naming the folder or
// the file that cannot be written. `animator` must outlive the sinks.
std::vector<std::unique_ptr<TrackSink>> folderSinks(const std::string& folder, const TrackStream& stream,
                                                    const FaceAnimator& animator);

}  // namespace facsimile::track
