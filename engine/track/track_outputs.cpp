#include "track/track_outputs.h"

#include <filesystem>

#include "core/error.h"
#include "track/sinks/au_plot_sink.h"
#include "track/sinks/csv_sink.h"
#include "track/sinks/finishing_room_sink.h"
#include "track/sinks/gltf_sink.h"
#include "track/sinks/regions_json_sink.h"
#include "track/sinks/video_sink.h"

namespace facsimile::track {

std::vector<std::unique_ptr<TrackSink>> folderSinks(const std::string& folder, const TrackStream& stream,
                                                    const FaceAnimator& animator) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder, ec)) throw InputError("-o '" + folder + "': cannot create the folder");
  const fs::path at(folder);
  std::vector<std::unique_ptr<TrackSink>> sinks;
  // First: its room goes back before any other sink finishes.
  sinks.push_back(std::make_unique<FinishingRoomSink>(folder));
  sinks.push_back(std::make_unique<CsvSink>(folder, stream.fps));
  sinks.push_back(std::make_unique<AuPlotSink>((at / "aus.csv").string(), (at / "aus.png").string(), stream.fps,
                                               "AU intensities of " + stream.input));
  sinks.push_back(std::make_unique<RegionsJsonSink>((at / "regions.json").string()));
  sinks.push_back(std::make_unique<VideoSink>((at / "overlay").string(), stream, VideoSink::Picture::Overlay));
  sinks.push_back(std::make_unique<VideoSink>((at / "face").string(), stream, VideoSink::Picture::Face));
  sinks.push_back(std::make_unique<VideoSink>((at / "side_by_side").string(), stream, VideoSink::Picture::SideBySide));
  sinks.push_back(std::make_unique<GltfSink>(animator, (at / "animation.glb").string(), stream.fps,
                                             "track of " + fs::path(stream.input).filename().string()));
  return sinks;
}

}  // namespace facsimile::track
