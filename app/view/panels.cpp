#include "app/view/panels.h"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "face/expressions.h"
#include "render/render_mode.h"

namespace facsimile::app::view {

namespace {

constexpr float kDragDegrees = 0.4f;  // as `facsimile show`
constexpr float kZoomStep = 1.1f;     // per wheel notch

constexpr ImGuiWindowFlags kFixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                    ImGuiWindowFlags_NoSavedSettings;
constexpr ImGuiWindowFlags kBare = kFixed | ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground |
                                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoFocusOnAppearing;

void place(const Rect& at) {
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(at.x), static_cast<float>(at.y)));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(at.width), static_cast<float>(at.height)));
}

std::string frameText(const PlaybackInfo& info) {
  char text[96];
  if (info.frameCount > 0)
    std::snprintf(text, sizeof text, "frame %d / %d", info.frame, info.frameCount);
  else
    std::snprintf(text, sizeof text, "frame %d", info.frame);
  return text;
}

const char* modeLabel(render::RenderMode mode) {
  switch (mode) {
    case render::RenderMode::Wire:
      return "wireframe";
    case render::RenderMode::Flat:
      return "flat";
    case render::RenderMode::Textured:
      return "textured";
  }
  return "";
}

// Bare windows draw nothing but their text: no border line over a panel's pixels.
void pushBare(ImVec2 padding) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, padding);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0.0f);
}

}  // namespace

void drawCaptions(const ViewLayout& layout, const ViewerState& state, const PlaybackInfo& info) {
  pushBare(ImVec2(2, 3));
  place(layout.videoCaption);
  ImGui::Begin("##video caption", nullptr, kBare);
  ImGui::Text("%s  |  %s%s  |  %.1f fps", frameText(info).c_str(), info.tracking.c_str(),
              info.ended       ? "  |  end"
              : !state.playing ? "  |  paused"
                               : "",
              info.fps);
  ImGui::End();
  place(layout.faceCaption);
  ImGui::Begin("##face caption", nullptr, kBare);
  ImGui::Text("3D face  |  %s  |  %s", modeLabel(state.face.mode),
              state.follow           ? "follows the tracking"
              : state.preset.empty() ? "set by hand"
                                     : state.preset.c_str());
  ImGui::End();
  ImGui::PopStyleVar(2);
}

void drawControls(const Rect& at, ViewerState& state, const PlaybackInfo& info) {
  place(at);
  ImGui::Begin("Controls", nullptr, kFixed);
  ImGui::TextWrapped("%s", info.input.c_str());
  ImGui::Separator();

  ImGui::TextUnformatted("Playback");
  if (ImGui::Button(state.playing ? "Pause" : "Play ", ImVec2(60, 0))) state.playing = !state.playing;
  ImGui::SameLine();
  if (ImGui::Button("Step")) state.step = true, state.playing = false;
  ImGui::SameLine();
  if (ImGui::Button(info.live ? "Track anew" : "Restart")) state.restart = true;
  ImGui::Text("%s%s", frameText(info).c_str(), info.ended ? " (the end)" : "");
  ImGui::Separator();

  ImGui::TextUnformatted("Overlay");
  int flow = static_cast<int>(state.overlay.flow);
  ImGui::RadioButton("no flow", &flow, static_cast<int>(FlowOverlay::None));
  ImGui::SameLine();
  ImGui::RadioButton("colour", &flow, static_cast<int>(FlowOverlay::Colour));
  ImGui::SameLine();
  ImGui::RadioButton("arrows", &flow, static_cast<int>(FlowOverlay::Arrows));
  state.overlay.flow = static_cast<FlowOverlay>(flow);
  ImGui::Checkbox("tracked regions", &state.overlay.regions);
  ImGui::Separator();

  ImGui::TextUnformatted("3D face (drag to orbit, wheel to zoom)");
  int mode = static_cast<int>(state.face.mode);
  ImGui::RadioButton("wire", &mode, static_cast<int>(render::RenderMode::Wire));
  ImGui::SameLine();
  ImGui::RadioButton("flat", &mode, static_cast<int>(render::RenderMode::Flat));
  ImGui::SameLine();
  ImGui::RadioButton("textured", &mode, static_cast<int>(render::RenderMode::Textured));
  state.face.mode = static_cast<render::RenderMode>(mode);
  if (ImGui::Button("Reset view")) state.face.camera = state.framed;
  ImGui::SameLine();
  ImGui::Checkbox("follow the tracking", &state.follow);
  const auto& presets = face::expressionNames();
  for (size_t i = 0; i < presets.size(); ++i) {
    if (i % 3 != 0) ImGui::SameLine();
    if (ImGui::Button(presets[i].c_str(), ImVec2(86, 0))) state.choosePreset(presets[i]);
  }
  if (ImGui::Button("neutral", ImVec2(86, 0))) {
    std::fill(state.sliders.begin(), state.sliders.end(), 0.0f);
    state.preset.clear();
    state.follow = false;
  }
  ImGui::Separator();

  ImGui::TextUnformatted("Action Units (0..1)");
  ImGui::BeginChild("sliders", ImVec2(0, 0), false);
  const auto& names = ViewerState::sliderNames();
  ImGui::PushItemWidth(-48);
  for (size_t i = 0; i < names.size(); ++i)
    if (ImGui::SliderFloat(names[i].c_str(), &state.sliders[i], 0.0f, 1.0f, "%.2f")) {
      state.follow = false;  // a hand on a slider takes the face over
      state.preset.clear();
    }
  ImGui::PopItemWidth();
  ImGui::EndChild();
  ImGui::End();
}

void drawCurves(const Rect& at, const std::vector<std::string>& names, const std::vector<std::vector<float>>& curves) {
  place(at);
  ImGui::Begin("AU intensities (0-5) so far", nullptr, kFixed);
  bool any = false;
  const float width = ImGui::GetContentRegionAvail().x - 60.0f;
  for (size_t i = 0; i < names.size() && i < curves.size(); ++i) {
    const std::vector<float>& curve = curves[i];
    if (curve.empty() || *std::max_element(curve.begin(), curve.end()) <= 0.0f) continue;
    any = true;
    const int count = static_cast<int>(std::min<size_t>(curve.size(), kCurveFrames));
    const float* first = curve.data() + (curve.size() - count);
    char overlay[32];
    std::snprintf(overlay, sizeof overlay, "%.2f", curve.back() + 0.0f);  // + 0: no "-0.00"
    ImGui::PlotLines(names[i].c_str(), first, count, 0, overlay, 0.0f, 5.0f, ImVec2(std::max(width, 60.0f), 34.0f));
  }
  if (!any)
    ImGui::TextDisabled("No Action Unit has risen above 0 yet (the first frames teach the tracker the neutral face).");
  ImGui::End();
}

void handleFaceMouse(const Rect& face, ViewerState& state) {
  pushBare(ImVec2(0, 0));
  place(face);
  ImGui::Begin("##face mouse", nullptr, kBare | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::InvisibleButton("face", ImVec2(static_cast<float>(face.width), static_cast<float>(face.height)));
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive() && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f))
    state.face.camera.orbit(-io.MouseDelta.x * kDragDegrees, io.MouseDelta.y * kDragDegrees);
  if (ImGui::IsItemHovered() && io.MouseWheel != 0.0f) state.face.camera.zoom(std::pow(kZoomStep, io.MouseWheel));
  ImGui::End();
  ImGui::PopStyleVar(2);
}

void handleKeys(ViewerState& state) {
  if (ImGui::GetIO().WantTextInput) return;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Space), false)) state.playing = !state.playing;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_RightArrow)) || ImGui::IsKeyPressed(GLFW_KEY_PERIOD))
    state.step = true, state.playing = false;
  if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) state.restart = true;
  if (ImGui::IsKeyPressed(GLFW_KEY_1, false)) state.face.mode = render::RenderMode::Wire;
  if (ImGui::IsKeyPressed(GLFW_KEY_2, false)) state.face.mode = render::RenderMode::Flat;
  if (ImGui::IsKeyPressed(GLFW_KEY_3, false)) state.face.mode = render::RenderMode::Textured;
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false) || ImGui::IsKeyPressed(GLFW_KEY_Q, false))
    state.quit = true;
}

}  // namespace facsimile::app::view
