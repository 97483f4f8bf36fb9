#include "motion/lip_finder.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "motion/anthropometric.h"

namespace facsimile::motion {

namespace {

// Where the mouth is looked for, in the face box's fractions: across the middle,
// from under the nose to above the chin.
constexpr double kSearchLeft = 0.2, kSearchRight = 0.8, kSearchTop = 0.62, kSearchBottom = 0.97;
// A mouth's width, in the face box's width.
constexpr double kMinWidth = 0.18, kMaxWidth = 0.6;
// The valley's reach above and below (the lips' thickness, about), and the middle
// columns its row is chosen over, in the face box's width.
constexpr double kValleyReach = 0.04, kMiddleShare = 0.12;
// The least valley depth (grey levels) that is a mouth's line, the share of it that
// the line keeps out to the corners, and the columns it may fade for on the way.
constexpr double kMinDepth = 3.0, kEndShare = 0.3;
constexpr int kMaxGap = 2;
// The lips' outer edges above and below the line, in the mouth's width.
constexpr double kUpperLip = 0.17, kLowerLip = 0.2;

// The dark band round the lip line at `row` over the columns mid ± half: the rows
// darker than halfway from the darkest grey within a lip's thickness (k) of the
// line to the brightest within three — the line itself between closed lips, the
// gap between parted ones (cap13_edit2: 0.12-0.17 inter-ocular distances closed,
// 0.2-0.38 open; r 0.90 with an independent detector's inner-lip gap); and the
// lips' own darkness round it, for how thick they are.
struct Band {
  double dark = 0.0;  // the rows darker than halfway (darkRows), to a fraction of a row
  double lips = 0.0;  // the rows darker than three quarters of the way (lipRows), to a fraction of a row
};

// How far from row value `a` to row value `b` the grey crosses `level` (0-1 between
// the rows where it lies between them).
double fraction(double level, double a, double b) { return (level - a) / std::max(1e-6, b - a); }

// The run of rows darker than `level` through row `at` of `profile` (itself darker):
// its height between where the profile crosses `level` above and below it,
// interpolated between rows (counted in whole rows it jumps by one as the lips part);
// `atEnd` counts where the run reaches the profile's end.
double darkRun(const std::vector<double>& profile, int at, double level, double atEnd) {
  const int n = static_cast<int>(profile.size());
  int up = at, down = at;
  while (up > 0 && profile[up - 1] < level) --up;
  while (down < n - 1 && profile[down + 1] < level) ++down;
  const auto crossing = [&](int inside, int outside) {
    if (outside < 0 || outside >= n) return atEnd;
    return std::clamp(fraction(level, profile[inside], profile[outside]), 0.0, 1.0);
  };
  return (down - up) + crossing(up, up - 1) + crossing(down, down + 1);
}

Band darkBand(const cv::Mat& grey, int row, int mid, int half, int k) {
  const int x0 = std::max(0, mid - half), x1 = std::min(grey.cols - 1, mid + half);
  std::vector<double> profile(grey.rows, 0.0);
  for (int y = 0; y < grey.rows; ++y) {
    for (int x = x0; x <= x1; ++x) profile[y] += grey.at<float>(y, x);
    profile[y] /= x1 - x0 + 1;
  }
  int at = row;
  for (int y = std::max(0, row - k); y <= std::min(grey.rows - 1, row + k); ++y)
    if (profile[y] < profile[at]) at = y;
  double bright = profile[at];
  for (int y = std::max(0, at - 3 * k); y <= std::min(grey.rows - 1, at + 3 * k); ++y)
    bright = std::max(bright, profile[y]);
  const double halfway = 0.5 * (profile[at] + bright);
  // The lips' own darkness round the line: each side out to where the grey has come
  // three quarters of the way back to the skin's on that side, interpolated between
  // rows (pressed lips roll in and show less of themselves; the line's shadow
  // alone, darkRows, moves by whole rows).
  auto reach = [&](int step) {
    double skin = profile[at];
    for (int d = 1; d <= 3 * k; ++d) {
      const int y = at + step * d;
      if (y < 0 || y >= grey.rows) break;
      skin = std::max(skin, profile[y]);
    }
    const double level = profile[at] + 0.75 * (skin - profile[at]);
    for (int d = 1; d <= 3 * k; ++d) {
      const int y = at + step * d;
      if (y < 0 || y >= grey.rows) break;
      if (profile[y] >= level) {
        return d - 1 + fraction(level, profile[y - step], profile[y]);
      }
    }
    return static_cast<double>(3 * k);
  };
  // The band's height between where the grey crosses halfway above and below it: a
  // parting a row wide read either together or parted in whole rows.
  return {darkRun(profile, at, halfway, 0.0), reach(-1) + reach(+1)};
}

}  // namespace

std::optional<LipBox> findLips(const cv::Mat& frame, const cv::Rect& face, double nearY) {
  if (frame.empty() || (frame.depth() != CV_8U && !(frame.depth() == CV_32F && frame.channels() == 1)) ||
      face.width <= 0 || face.height <= 0)
    return {};
  const cv::Rect search = cv::Rect(static_cast<int>(face.x + kSearchLeft * face.width),
                                   static_cast<int>(face.y + kSearchTop * face.height),
                                   static_cast<int>((kSearchRight - kSearchLeft) * face.width),
                                   static_cast<int>((kSearchBottom - kSearchTop) * face.height)) &
                          cv::Rect(0, 0, frame.cols, frame.rows);
  if (search.width < 12 || search.height < 8) return {};
  cv::Mat grey;
  if (frame.channels() == 4) cv::cvtColor(frame(search), grey, cv::COLOR_BGRA2GRAY);
  else if (frame.channels() == 3) cv::cvtColor(frame(search), grey, cv::COLOR_BGR2GRAY);
  else grey = frame(search).clone();
  grey.convertTo(grey, CV_32F);
  cv::GaussianBlur(grey, grey, cv::Size(), std::max(0.7, face.width / 200.0));

  // The valley: how much darker a pixel is than both its neighbours k rows above and
  // below — the line where the lips meet is the lower face's darkest horizontal line.
  const int k = std::max(2, static_cast<int>(std::lround(kValleyReach * face.width)));
  cv::Mat valley(grey.size(), CV_32F, cv::Scalar(0));
  for (int y = k; y < grey.rows - k; ++y)
    for (int x = 0; x < grey.cols; ++x) {
      const float v = grey.at<float>(y, x), above = grey.at<float>(y - k, x), below = grey.at<float>(y + k, x);
      valley.at<float>(y, x) = std::max(0.0f, std::min(above, below) - v);
    }
  // Its row: the strongest over the middle columns (the lips' middle, round the midline).
  const int mid = static_cast<int>(std::lround(face.x + face.width / 2.0 - search.x));
  const int half = std::max(2, static_cast<int>(kMiddleShare * face.width / 2.0));
  int row = -1;
  double strongest = 0.0;
  const bool near = std::isfinite(nearY);
  for (int y = k; y < grey.rows - k; ++y) {
    if (near && std::abs(search.y + y - nearY) > 2 * k) continue;
    double sum = 0.0;
    for (int x = std::max(0, mid - half); x <= std::min(grey.cols - 1, mid + half); ++x) sum += valley.at<float>(y, x);
    if (sum > strongest) strongest = sum, row = y;
  }
  if (row < 0) return {};
  const double depth = strongest / (2 * half + 1);
  if (depth < kMinDepth) return {};
  // Along the line, out from the middle each way while it stays dark (following it
  // a row up or down a column, as a smile curves it): its ends are the corners.
  auto walk = [&](int step, double& endY) {
    int x = mid, y = row;
    int misses = 0, last = mid;
    while (x + step >= 0 && x + step < grey.cols && misses <= kMaxGap) {
      x += step;
      int bestY = y;
      for (int dy = -1; dy <= 1; ++dy) {
        const int yy = std::clamp(y + dy, 0, grey.rows - 1);
        if (valley.at<float>(yy, x) > valley.at<float>(bestY, x)) bestY = yy;
      }
      if (valley.at<float>(bestY, x) >= kEndShare * depth) {
        y = bestY, last = x, misses = 0;
      } else {
        ++misses;
      }
    }
    endY = y;
    return last;
  };
  double leftY = row, rightY = row;
  const int left = walk(-1, leftY), right = walk(+1, rightY);
  const double width = right - left;
  if (width < kMinWidth * face.width || width > kMaxWidth * face.width) return {};
  LipBox out;
  const Band band = darkBand(grey, row, mid, half, k);
  out.darkRows = band.dark;
  out.lipRows = band.lips;
  out.left = search.x + left;
  out.right = search.x + right;
  out.cornerY = search.y + 0.5 * (leftY + rightY);
  // The lips' outer edges by the mouth's usual proportions round its line.
  out.top = search.y + row - kUpperLip * width;
  out.bottom = search.y + row + kLowerLip * width;
  return out;
}

std::optional<LipBox> findLips(const ImageF& image, const std::vector<Point>& faceQuad, double nearY) {
  if (image.channels != 1 || image.data.empty()) return {};
  const FaceBox b = faceBoxOf(faceQuad);
  if (!(b.width > 0.0 && b.height > 0.0)) return {};
  // A header on the image's floats: findLips copies what it reads.
  const cv::Mat frame(image.height, image.width, CV_32F, const_cast<float*>(image.data.data()));
  return findLips(frame, cv::Rect(static_cast<int>(std::lround(b.x)), static_cast<int>(std::lround(b.y)),
                                  static_cast<int>(std::lround(b.width)), static_cast<int>(std::lround(b.height))),
                  nearY);
}

std::optional<double> darkOpening(const ImageF& image, const std::vector<Point>& outline) {
  if (image.channels != 1 || image.data.empty() || outline.size() < 3) return {};
  const Bounds box = boundsOf(outline);
  const double width = box.width(), height = std::max(1.0, box.height()), middle = 0.5 * (box.minY + box.maxY);
  const int x0 = static_cast<int>(std::lround(box.minX + 0.375 * width)),
            x1 = static_cast<int>(std::lround(box.minX + 0.625 * width));
  // Rows from a mouth's height above its middle to three below (the jaw drops), as far
  // as the image goes.
  const int y0 = std::max(0, static_cast<int>(std::floor(middle - height)));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(middle + 3.0 * height)));
  // The cheeks just beside the mouth's corners, 0.05 to 0.2 of its width out on each
  // side (further out, a wide-open mouth's outline reaches the shading of the face's
  // edge).
  const int c0 = static_cast<int>(std::lround(box.minX - 0.2 * width)), c1 = static_cast<int>(std::lround(box.maxX + 0.05 * width));
  const int cw = std::max(1, static_cast<int>(std::lround(0.15 * width)));
  const int r0 = static_cast<int>(std::lround(box.minY)), r1 = std::max(r0 + 1, static_cast<int>(std::lround(box.maxY)));
  if (x1 <= x0 || y1 <= y0 || middle < y0 || middle > y1 || c0 < 0 || c1 + cw > image.width || r0 < 0 ||
      r1 > image.height)
    return {};
  std::vector<float> cheeks;
  for (int y = r0; y < r1; ++y)
    for (int k = 0; k < cw; ++k) cheeks.push_back(image.at(c0 + k, y)), cheeks.push_back(image.at(c1 + k, y));
  std::nth_element(cheeks.begin(), cheeks.begin() + cheeks.size() / 2, cheeks.end());
  const double dark = kOpeningDark * cheeks[cheeks.size() / 2];
  std::vector<double> rows;
  for (int y = y0; y <= y1; ++y) {
    double sum = 0.0;
    for (int x = x0; x < x1; ++x) sum += image.at(x, y);
    rows.push_back(sum / (x1 - x0));
  }
  // The darkest row within half a mouth's height of its middle.
  const int centre = static_cast<int>(std::lround(middle)) - y0, reach = static_cast<int>(std::lround(0.5 * height));
  int darkest = centre;
  for (int r = std::max(0, centre - reach); r <= std::min<int>(rows.size() - 1, centre + reach); ++r)
    if (rows[r] < rows[darkest]) darkest = r;
  if (rows[darkest] >= dark) return 0.0;
  // Half a row beyond where the run leaves the rows looked at.
  return darkRun(rows, darkest, dark, 0.5);
}

std::vector<Point> lipOutline(const LipBox& lips) {
  const double cx = 0.5 * (lips.left + lips.right), quarter = 0.25 * (lips.right - lips.left);
  // The lower lip's curve: under the bow's peaks a little above its middle.
  const double belowPeaks = lips.cornerY + 0.85 * (lips.bottom - lips.cornerY);
  return {{lips.left, lips.cornerY},
          {cx - quarter, lips.top},
          {cx, lips.top + 0.2 * (lips.cornerY - lips.top)},
          {cx + quarter, lips.top},
          {lips.right, lips.cornerY},
          {cx + quarter, belowPeaks},
          {cx, lips.bottom},
          {cx - quarter, belowPeaks}};
}

}  // namespace facsimile::motion
