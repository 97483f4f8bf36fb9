// The viewer's face following the tracker (app/view/viewer_state.h): the sliders show
// the AUs on both sides, and an AU the tracker reads on each side moves the face by
// its sides — a one-sided smile stays one-sided — until a preset takes over.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/view/viewer_state.h"
#include "motion/action_units.h"

using facsimile::app::view::ViewerState;

namespace {

// The tracker's intensities (0-5, actionUnitNames() order) with `set` and 0 elsewhere.
std::vector<double> tracked(const std::vector<std::pair<std::string, double>>& set) {
  const auto& names = facsimile::motion::actionUnitNames();
  std::vector<double> out(names.size(), 0.0);
  for (const auto& [au, value] : set)
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == au) out[i] = value;
  return out;
}

float slider(const ViewerState& state, const std::string& au) {
  const auto& names = ViewerState::sliderNames();
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == au) return state.sliders[i];
  ADD_FAILURE() << "no slider " << au;
  return 0.0f;
}

}  // namespace

TEST(ViewerState, AOneSidedSmileMovesTheFaceOnOneSide) {
  ViewerState state;
  state.followTracked(tracked({{"AU12", 2.5}, {"AU12_L", 5.0}, {"AU12_R", 0.0}, {"AU45", 5.0}}));
  EXPECT_FLOAT_EQ(slider(state, "AU12"), 0.5f);  // the slider: both sides' mean
  const auto face = state.intensities();
  EXPECT_FLOAT_EQ(face.at("AU12_L"), 1.0f);
  EXPECT_FALSE(face.contains("AU12")) << "by its sides, not by both and its sides";
  EXPECT_FALSE(face.contains("AU12_R"));
  // AU45 has no one-sided targets (AU45_L is each eye's closure): it moves the face itself.
  EXPECT_FLOAT_EQ(face.at("AU45"), 1.0f);
}

TEST(ViewerState, ASmileOnBothSidesMovesBothSides) {
  ViewerState state;
  state.followTracked(tracked({{"AU12", 5.0}, {"AU12_L", 5.0}, {"AU12_R", 5.0}}));
  const auto face = state.intensities();
  EXPECT_FLOAT_EQ(face.at("AU12_L"), 1.0f);
  EXPECT_FLOAT_EQ(face.at("AU12_R"), 1.0f);
  EXPECT_FALSE(face.contains("AU12"));
}

TEST(ViewerState, APresetStopsFollowingTheSides) {
  ViewerState state;
  state.followTracked(tracked({{"AU12_L", 5.0}}));
  state.choosePreset("happiness");
  const auto face = state.intensities();
  EXPECT_FALSE(face.contains("AU12_L"));
  EXPECT_TRUE(face.contains("AU12")) << "the preset's smile, on both sides";
}
