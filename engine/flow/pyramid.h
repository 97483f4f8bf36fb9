// Level sizes of the coarse-to-fine pyramid, shared by both backends so that they
// agree on every level's shape: level l+1 is ceil(w/2) × ceil(h/2) of level l.
#pragma once

#include <vector>

namespace facsimile::flow {

struct LevelSize {
  int width;
  int height;
};

inline std::vector<LevelSize> pyramidSizes(int width, int height, int levels) {
  std::vector<LevelSize> sizes{{width, height}};
  for (int l = 1; l < levels; ++l) sizes.push_back({(sizes.back().width + 1) / 2, (sizes.back().height + 1) / 2});
  return sizes;
}

}  // namespace facsimile::flow
