#include "track/face_identity.h"

#include <cmath>

namespace facsimile::track {

namespace {

motion::Point centreOf(const std::vector<motion::Point>& quad) {
  motion::Point c{0.0, 0.0};
  for (const motion::Point& p : quad) c = {c.x + p.x / quad.size(), c.y + p.y / quad.size()};
  return c;
}

double widthOf(const std::vector<motion::Point>& quad) {
  return 0.5 * (std::hypot(quad[1].x - quad[0].x, quad[1].y - quad[0].y) +
                std::hypot(quad[2].x - quad[3].x, quad[2].y - quad[3].y));
}

}  // namespace

bool samePlace(const std::vector<motion::Point>& before, const std::vector<motion::Point>& now) {
  if (before.size() != 4 || now.size() != 4) return false;
  const double w0 = widthOf(before), w1 = widthOf(now);
  const motion::Point a = centreOf(before), b = centreOf(now);
  return w1 > 0.67 * w0 && w1 < 1.5 * w0 && std::hypot(a.x - b.x, a.y - b.y) < 0.5 * w0;
}

int FaceIdentities::startTrack(const std::vector<motion::Point>& face, int frame, bool cutSince) {
  const bool foundAgain = current_ >= 0 && !cutSince &&
                          frame - lastFrame_ <= std::lround(kShortLossSeconds * fps_) && samePlace(lastFace_, face);
  if (!foundAgain) current_ = next_++;
  follow(face, frame);
  return current_;
}

void FaceIdentities::follow(const std::vector<motion::Point>& face, int frame) {
  lastFace_ = face;
  lastFrame_ = frame;
}

}  // namespace facsimile::track
