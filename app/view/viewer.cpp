#include "app/view/viewer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "app/view/frame_composer.h"
#include "app/view/imgui_layer.h"
#include "app/view/layout.h"
#include "app/view/panels.h"
#include "app/view/video_overlay.h"
#include "app/view/view_input.h"
#include "app/view/viewer_state.h"
#include "core/error.h"
#include "face/expressions.h"
#include "io/color_image.h"
#include "io/image_io.h"
#include "motion/action_units.h"
#include "motion/regions_json.h"
#include "render/presenter.h"
#include "render/render_mode.h"
#include "render/renderer.h"
#include "render/window.h"
#include "synth/au_timeline.h"
#include "track/frame_tracker.h"
#include "track/face_from_frame.h"
#include "track/head_pose_from_face.h"

namespace facsimile::app::view {

namespace {

using Clock = std::chrono::steady_clock;

FlowOverlay parseOverlay(const std::string& name) {
  if (name == "none") return FlowOverlay::None;
  if (name == "colour" || name == "color") return FlowOverlay::Colour;
  if (name == "arrows") return FlowOverlay::Arrows;
  throw InputError("--overlay '" + name + "': expected none, colour or arrows");
}

// The input and the tracking on it, from its first frame; made anew by Restart.
struct Playback {
  std::unique_ptr<ViewInput> input;
  std::unique_ptr<track::FrameTracker> session;
  cv::Mat colour;  // the frame shown
  int frame = 0;
  bool ended = false;
  double trackMs = 0.0;  // a running mean of the time one frame takes to track
};

}  // namespace

void runViewer(const ViewerSettings& s) {
  // Everything a user can get wrong is refused before a window opens.
  int width = 0, height = 0;
  parseSize(s.size, "--size", width, height);
  checkWindowSize(width, height, "--size");
  if (s.frames < 0) throw InputError("--frames " + std::to_string(s.frames) + ": expected 1 or more");
  if (!s.screenshot.empty()) io::checkImageWritable(s.screenshot);
  if (!s.input.empty() && s.camera >= 0) throw InputError("view: give an input or --camera, not both");
  track::checkNeutralFrames(s.neutralFrames);
  const int frames = !s.screenshot.empty() && s.frames == 0 ? 1 : s.frames;
  ViewerState state;
  state.face.mode = render::parseRenderMode(s.mode);
  state.overlay.flow = parseOverlay(s.overlay);
  state.overlay.regions = s.regionsOverlay;
  state.playing = !s.paused;
  if (!s.expression.empty()) state.choosePreset(s.expression);  // InputError naming the presets
  const bool synthetic = s.input.empty() && s.camera < 0;
  const synth::Sequence sequence = synth::parseSequence(s.sequence.empty() ? "surprise" : s.sequence);
  if (!synthetic && !s.sequence.empty()) throw InputError("--sequence: only without an input or a camera");
  if (synthetic && !s.regions.empty()) throw InputError("--regions: the built-in sequence knows its own regions");

  // A file or a camera is opened before the window: a missing one is one line, display or not.
  auto openGiven = [&]() -> std::unique_ptr<ViewInput> {
    if (!s.input.empty()) return openVideo(s.input);
    return openCamera(s.camera);
  };
  std::unique_ptr<ViewInput> given;
  if (!synthetic) given = openGiven();
  std::optional<motion::FaceRegions> regions;
  if (!s.regions.empty()) regions = motion::readRegionsFile(s.regions, given->width(), given->height());

  render::WindowSystem system;  // NoDisplayError: the command says so on one line
  gpu::ContextOptions options;
  options.device = deviceOption();
  const gpu::Context context(system.contextOptions(options));
  fit::FaceAssets face = fit::loadFace(s.face);
  // Unless a face is given, a video's or a camera's person gets their own, as in
  // `track`: the generic face fitted to the first tracked frame (one try).
  bool fitPending = !synthetic && s.face.generic();
  auto openInput = [&]() { return synthetic ? openSynthetic(context, face, sequence) : openGiven(); };
  // The flows' device, kept across restarts: each tracking session started on it
  // finds stage 1 compiled (2-3 s on llvmpipe). Made before the playback, whose
  // session runs on it.
  const std::unique_ptr<gpu::Context> flowContext = s.backend == Backend::Gpu ? makeContext() : nullptr;
  // After the context: the synthetic input renders on it and must go first.
  Playback play;
  play.input = synthetic ? openInput() : std::move(given);
  if (!regions) regions = play.input->knownRegions();

  track::FrameTrackerSettings tracking;
  tracking.regions = regions;
  tracking.flowWithoutFace = true;  // the overlay shows the flow while a face is searched for
  tracking.flow = s.flow;
  tracking.backend = s.backend;
  tracking.neutralFrames = s.neutralFrames;
  tracking.fps = play.input->fps();
  tracking.flowContext = flowContext.get();
  const bool live = play.input->live();
  const std::string description = play.input->description();

  // The next frame, tracked; at the end the viewer stays on the last one, paused.
  auto advance = [&] {
    cv::Mat colour;
    ImageF gray;
    if (!play.input->read(colour, gray)) {
      play.ended = true;
      state.playing = false;
      return;
    }
    if (!play.session) play.session = std::make_unique<track::FrameTracker>(tracking, gray.width, gray.height);
    const auto start = Clock::now();  // the flow's set-up (pipelines compiled) is not a frame's
    play.session->add(colour, gray);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    play.trackMs = play.frame == 0 ? ms : 0.8 * play.trackMs + 0.2 * ms;
    play.colour = colour;
    ++play.frame;
  };
  auto restart = [&] {
    if (!live) play.input = openInput();
    play.session.reset();
    play.frame = 0;
    play.ended = false;
    advance();
    if (play.frame == 0) throw InputError("input '" + description + "': no frames when played again");
  };
  advance();
  if (play.frame == 0) throw InputError("input '" + description + "': no frames");

  render::Renderer renderer(context);
  renderer.setMesh(face.mesh);
  renderer.setTexture(face.texture);
  std::vector<glm::vec3> positions = face.mesh.positions;
  face::AuIntensities shownIntensities;
  bool redeform = true;  // the face is new: deformed whatever the intensities
  std::vector<motion::Point> poseReference;  // the face quad of the track the head pose is read against
  int poseTrack = -1;

  render::Window window(system, context, width, height, "facsimile view");
  render::Presenter presenter(context, window);
  ImGuiLayer ui(context, window);
  FrameComposer composer(context, ui);
  {
    const ViewLayout first = layoutView(width, height, play.colour.cols, play.colour.rows);
    state.framed =
        render::Camera::framing(face.mesh.positions, static_cast<float>(first.face.width) / first.face.height);
    state.face.camera = state.framed;
  }
  if (frames == 0)
    std::printf(
        "facsimile view: %s; Space play/pause, Right step, R restart, 1/2/3 wire/flat/textured, drag the face "
        "to orbit, wheel to zoom, Esc or Q quit\n",
        description.c_str());

  ImageRGBA videoPixels, shot;
  struct VideoKey {
    int frame = -1, width = 0, height = 0;
    FlowOverlay flow{};
    bool regions = false;
    bool operator==(const VideoKey&) const = default;
  } drawnVideo;
  auto lastAdvance = Clock::now();
  int shown = 0;
  while (!window.shouldClose() && !state.quit) {
    if (frames == 0 && !state.playing)
      window.waitEventsFor(1.0 / 30.0);  // idle, but the UI still answers at once
    else
      window.pollEvents();
    (void)window.takeInput();  // the UI reads its input through ImGui

    if (state.restart) {
      state.restart = false;
      restart();
      lastAdvance = Clock::now();
    } else if (shown > 0 && !play.ended) {
      // Playing paces itself by the input's frame rate (a camera by its own frames;
      // --frames by the frames shown, one each, so a test sees what it asked for).
      const double period = 1.0 / std::max(play.input->fps(), 1.0);
      const bool due =
          frames > 0 || live || std::chrono::duration<double>(Clock::now() - lastAdvance).count() >= period;
      if (state.step || (state.playing && due)) {
        advance();
        lastAdvance = Clock::now();
      }
    }
    state.step = false;
    if (state.follow) state.followTracked(play.session->intensities());
    if (fitPending && play.session->tracked() && play.session->regions()) {
      fitPending = false;
      try {
        face = track::faceFromFrame(play.colour, *play.session->regions(), play.frame, play.session->landmarks());
        presenter.waitIdle();  // the last frame still draws the old mesh and texture
        renderer.setMesh(face.mesh);
        renderer.setTexture(face.texture);
        positions = face.mesh.positions;
        redeform = true;
      } catch (const InputError&) {
        // The fit refused the frame's points: the generic face stays.
      }
    }

    const VkExtent2D size = window.framebufferSize();
    const ViewLayout layout =
        layoutView(std::max<int>(size.width, kMinWindowWidth), std::max<int>(size.height, kMinWindowHeight),
                   play.colour.cols, play.colour.rows);
    PlaybackInfo info;
    info.input = description;
    info.frame = play.frame;
    info.frameCount = play.input->frameCount();
    info.ended = play.ended;
    info.live = live;
    info.tracking = play.session->state();
    info.fps = play.trackMs > 0.0 ? 1000.0 / play.trackMs : 0.0;
    ui.beginFrame();
    drawCaptions(layout, state, info);
    drawControls(layout.controls, state, info);
    drawCurves(layout.curves, motion::actionUnitNames(), play.session->curves());
    handleFaceMouse(layout.face, state);
    handleKeys(state);
    ui.endFrame();
    if (state.quit) break;

    face::AuIntensities intensities = state.intensities();
    // While the face follows the tracking, the head turns as track's 3D face does
    // (track/head_pose_from_face.h): the tracked face quad against its track's first,
    // yaw and roll (pitch not read: an expression moves its cue as much).
    const motion::FaceRegions* tracked = play.session->tracked() ? play.session->regions() : nullptr;
    if (state.follow && tracked) {
      const std::vector<motion::Point>& quad = (*tracked)[motion::RegionId::Face];
      if (play.session->tracks() != poseTrack) poseReference = quad, poseTrack = play.session->tracks();
      face::HeadPose pose = track::headPoseFromFaceQuad(poseReference, quad, track::assumedFocalPixels(play.colour.cols));
      pose.pitch = 0.0f;
      track::setHeadAus(pose, intensities);
    }
    if (redeform || intensities != shownIntensities) {
      // Deformed on the CPU (well under a millisecond) and drawn as given.
      face::deform(face.mesh, face.basis, intensities, positions);
      shownIntensities = intensities;
      redeform = false;
    }
    const VideoKey key{play.frame, layout.video.width, layout.video.height, state.overlay.flow, state.overlay.regions};
    if (!(key == drawnVideo)) {
      drawVideoPanel(play.colour, play.session->flow(), play.session->regions(), state.overlay, layout.video.width,
                     layout.video.height, videoPixels);
      drawnVideo = key;
    }
    render::View faceView = state.face;
    faceView.width = layout.face.width;
    faceView.height = layout.face.height;
    const bool last = frames > 0 && shown + 1 == frames;
    const bool presented = presenter.present(
        [&](VkCommandBuffer cmd, VkExtent2D extent) {
          composer.setVideo(videoPixels);
          renderer.record(cmd, positions, faceView);
          return composer.record(cmd, extent, &renderer.target(), layout.face, layout.video);
        },
        last && !s.screenshot.empty() ? &shot : nullptr);
    if (!presented) {  // minimised, or resized meanwhile
      window.waitEventsFor(0.05);
      continue;
    }
    if (++shown == frames) break;
  }
  presenter.waitIdle();
  if (!s.screenshot.empty()) {
    if (shot.empty()) throw Error("facsimile view: the window closed before frame " + std::to_string(frames));
    io::saveColor(s.screenshot, shot);
  }
}

}  // namespace facsimile::app::view
