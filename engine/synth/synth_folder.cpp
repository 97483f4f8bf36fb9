#include "synth/synth_folder.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"
#include "io/image_io.h"
#include "motion/action_units.h"
#include "motion/aus_csv.h"
#include "motion/regions_json.h"
#include "synth/sequence_renderer.h"

namespace facsimile::synth {

namespace fs = std::filesystem;

namespace {

// The truth of aus.csv's column `column` in a frame rendered with `intensities`
// (0-1): the AU of that name, and for each eye's closure (AU45_L, AU45_R) all that
// shuts that eye — a closure, a blink, a wink, either side's one-sided closure.
double truthOf(const face::AuIntensities& intensities, const std::string& column) {
  auto of = [&](const std::string& au) {
    const auto found = intensities.find(au);
    return found != intensities.end() ? static_cast<double>(found->second) : 0.0;
  };
  if (column == "AU45_L" || column == "AU45_R") {
    const std::string side = column.substr(4);  // "_L" or "_R"
    return std::min(1.0, of("AU43") + of("AU45") + of("AU43" + side) + of("AU46" + side));
  }
  // One side of an AU (AU12_L): the AU on both sides and on that side alone; an AU on
  // both sides (AU12) has the mean of its sides, as the tracker reads it.
  if (column.size() == 6 && (column.ends_with("_L") || column.ends_with("_R")))
    return std::min(1.0, of(column.substr(0, 4)) + of(column));
  return std::min(1.0, of(column) + 0.5 * (of(column + "_L") + of(column + "_R")));
}

}  // namespace

SynthResult writeSynthFolder(const gpu::Context& context, const fit::FaceAssets& face, const AuTimeline& timeline,
                             const std::string& folder, const SynthFraming& framing) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path frames = fs::path(folder) / "frames";
  std::error_code ec;
  fs::create_directories(frames, ec);
  if (!fs::is_directory(frames, ec)) throw InputError("-o '" + folder + "': cannot create the folder");

  SequenceRenderer renderer(context, face.mesh, face.basis, face.texture, framing.width, framing.height,
                            framing.faceHeight);
  // Regions first: a face whose features fall outside the frame is refused before
  // any frame is rendered.
  const std::string regions = motion::regionsToJson(renderer.neutralRegions()).dump(1) + "\n";
  io::writeFileAtomically((fs::path(folder) / "regions.json").string(), {regions.data(), regions.size()});

  // The truth of every column aus.csv has, whether or not the tracker reads it.
  std::ostringstream truth;
  motion::writeAusHeader(truth);
  for (int i = 0; i < timeline.frames; ++i) {
    const face::AuIntensities intensities = timeline.at(i);
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", i + 1);
    io::saveImage((frames / name).string(), renderer.render(intensities));
    motion::AuReadings row;
    for (const motion::AusColumn& c : motion::ausColumns()) row[c.au] = 5.0 * truthOf(intensities, c.au);  // OpenFace's 0-5
    motion::writeAusRow(truth, i + 1, 0, kFrameRate, 1.0, true, row);
  }
  // A folder written before by a longer run keeps no frames beyond this one's, so
  // that `track frames/` reads this sequence alone.
  for (int k = timeline.frames + 1;; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", k);
    if (!fs::remove(frames / name, ec)) break;
  }
  const std::string text = truth.str();
  io::writeFileAtomically((fs::path(folder) / "truth_aus.csv").string(), {text.data(), text.size()});
  SynthResult result;
  result.timeline = timeline;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace facsimile::synth
