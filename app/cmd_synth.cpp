// facsimile synth --sequence surprise|smile|blink [--photo P [--points F]] [--frames N]
// -o DIR: the closed loop's input — the textured face driven by a scripted AU
// timeline (engine/synth/au_timeline.h) rendered into 440×330 grey frames, with the
// truth and the first frame's regions (synth/synth_folder.h).
#include <cstdio>
#include <memory>
#include <string>

#include "app/commands.h"
#include "app/face_source.h"
#include "app/flow_options.h"
#include "core/error.h"
#include "io/folder_lock.h"
#include "synth/au_timeline.h"
#include "synth/sequence_renderer.h"
#include "synth/synth_folder.h"

namespace facsimile::app {

namespace {

struct SynthCommand {
  std::string sequence, output;
  fit::FaceSource source;
  int frames = 0;
  std::string size = "440x330";
  double faceHeight = 0.0;  // 0: SequenceRenderer's default share of the height
};

void run(const SynthCommand& c) {
  // Everything a user can get wrong is refused before a face is loaded or a frame drawn.
  const synth::Sequence sequence = synth::parseSequence(c.sequence);
  if (c.frames != 0 && c.frames < 2) throw InputError("--frames " + std::to_string(c.frames) + ": expected 2 or more");
  const synth::AuTimeline timeline = synth::scriptedTimeline(sequence, c.frames);
  synth::SynthFraming framing;
  parseSize(c.size, "--size", framing.width, framing.height);
  const auto faceHeight = [&] {
    char text[32];
    std::snprintf(text, sizeof text, "--face-height %g", c.faceHeight);
    return std::string(text);
  };
  if (c.faceHeight != 0.0 && !(c.faceHeight >= 40.0))
    throw InputError(faceHeight() + ": expected 40 px or more (0: the default)");
  if (c.faceHeight > synth::kFaceHeightShare * framing.height)
    throw InputError(faceHeight() + ": does not fit a " + c.size + " frame (at most " +
                     std::to_string(static_cast<int>(synth::kFaceHeightShare * framing.height)) + " px)");
  framing.faceHeight = c.faceHeight;
  const io::FolderLock lock(c.output);  // one run at a time into it
  const std::unique_ptr<gpu::Context> context = makeContext();
  const fit::FaceAssets face = fit::loadFace(c.source);
  const synth::SynthResult result = synth::writeSynthFolder(*context, face, timeline, c.output, framing);
  std::printf("%s: %d frames %dx%d grey (%s), %.1f fps; wrote frames/, truth_aus.csv, regions.json in '%s'\n",
              c.sequence.c_str(), timeline.frames, framing.width, framing.height, face.description.c_str(),
              timeline.frames / std::max(result.seconds, 1e-9), c.output.c_str());
}

}  // namespace

void registerSynth(CLI::App& app) {
  auto c = std::make_shared<SynthCommand>();
  auto* command = app.add_subcommand("synth", "render a scripted AU sequence on the 3D face: frames, truth, regions");
  command->add_option("--sequence", c->sequence,
                      "surprise (60 frames), smile (30), blink (42), or AUs joined by '+' (AU06, AU06+AU12: 50 frames)")
      ->required();
  addFaceSourceOptions(*command, c->source);
  command->add_option("--frames", c->frames, "frames (the sequence's shape stretched to fit; 0: its own length)")
      ->capture_default_str();
  command->add_option("--size", c->size, "the frames' size, WxH")->capture_default_str();
  command->add_option("--face-height", c->faceHeight,
                      "the neutral face's height (chin to hairline) in px; 0: 90% of the frame's")
      ->capture_default_str();
  command->add_option("-o,--output", c->output, "output folder (created if missing)")->required();
  command->callback([c] { run(*c); });
}

}  // namespace facsimile::app
