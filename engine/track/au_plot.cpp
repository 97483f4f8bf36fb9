#include "track/au_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "io/color_image.h"

namespace facsimile::track {

namespace {

constexpr int kWidth = 1200, kHeight = 480;
constexpr int kLeft = 60, kRight = 150, kTop = 44, kBottom = 48;  // margins: axes, legend, title, time axis
constexpr double kMaxIntensity = 5.0;

// Ten colours that stay apart on white (Tableau's), as BGR for OpenCV.
constexpr int kColours = 10;
const cv::Scalar kPalette[kColours] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44},  {40, 39, 214},   {189, 103, 148},
                               {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23}};

void text(cv::Mat& image, const std::string& s, cv::Point at, double scale, const cv::Scalar& colour) {
  cv::putText(image, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

// `points` joined in `style`: the pattern's on and off lengths (px) carried along the
// whole line, so that a dash continues round a corner.
void stroke(cv::Mat& image, const std::vector<cv::Point>& points, const CurveStyle& style, int thickness) {
  static const std::vector<double> kPatterns[] = {{}, {10, 6}, {2, 5}, {10, 4, 2, 4}};
  const cv::Scalar& colour = kPalette[style.colour];
  const std::vector<double>& pattern = kPatterns[style.pattern];
  if (pattern.empty()) {
    if (points.size() > 1) cv::polylines(image, points, false, colour, thickness, cv::LINE_AA);
    return;
  }
  size_t piece = 0;
  double left = pattern[0];  // of the current piece
  for (size_t i = 1; i < points.size(); ++i) {
    cv::Point2d a = points[i - 1];
    const cv::Point2d b = points[i];
    double length = cv::norm(b - a);
    while (length > 1e-9) {
      const double step = std::min(left, length);
      const cv::Point2d c = a + (b - a) * (step / length);
      if (piece % 2 == 0) cv::line(image, a, c, colour, thickness, cv::LINE_AA);
      a = c;
      length -= step;
      left -= step;
      if (left <= 1e-9) {
        piece = (piece + 1) % pattern.size();
        left = pattern[piece];
      }
    }
  }
}

}  // namespace

CurveStyle curveStyle(int k) {
  const int i = ((k % kStyles) + kStyles) % kStyles;
  return {i % kColours, i / kColours};
}

void writeAuPlot(const std::string& path, const motion::AusTable& table, double fps, const std::string& title) {
  cv::Mat image(kHeight, kWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  const int frames = static_cast<int>(table.success.size());
  const cv::Rect plot(kLeft, kTop, kWidth - kLeft - kRight, kHeight - kTop - kBottom);
  auto xAt = [&](double frame) {
    return plot.x + static_cast<int>(std::lround(plot.width * frame / std::max(1, frames - 1)));
  };
  auto yAt = [&](double value) {
    return plot.y + plot.height - static_cast<int>(std::lround(plot.height * std::clamp(value, 0.0, kMaxIntensity) / kMaxIntensity));
  };

  // No face: shaded, so a flat line there is read as "not measured", not as neutral.
  for (int f = 0; f < frames; ++f)
    if (!table.success[f])
      cv::rectangle(image, cv::Point(xAt(f - 0.5), plot.y), cv::Point(xAt(f + 0.5), plot.y + plot.height),
                    cv::Scalar(235, 235, 235), cv::FILLED);
  for (int level = 0; level <= 5; ++level) {
    const int y = yAt(level);
    cv::line(image, {plot.x, y}, {plot.x + plot.width, y}, level == 0 ? cv::Scalar(90, 90, 90) : cv::Scalar(215, 215, 215));
    text(image, std::to_string(level), {plot.x - 22, y + 5}, 0.45, cv::Scalar(60, 60, 60));
  }
  // Time ticks at a round step that gives five to ten of them.
  const double seconds = std::max(1, frames - 1) / fps;
  double step = 0.1;
  for (double s : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0})
    if (seconds / s <= 10.0) {
      step = s;
      break;
    }
  for (double t = 0.0; t <= seconds + 1e-9; t += step) {
    const int x = xAt(t * fps);
    cv::line(image, {x, plot.y + plot.height}, {x, plot.y + plot.height + 5}, cv::Scalar(90, 90, 90));
    char label[32];
    std::snprintf(label, sizeof label, step < 1.0 ? "%.1f s" : "%.0f s", t);
    text(image, label, {x - 14, plot.y + plot.height + 22}, 0.42, cv::Scalar(60, 60, 60));
  }
  text(image, title + "  (intensity 0-5 over time)", {kLeft, 28}, 0.6, cv::Scalar(20, 20, 20));

  int legend = 0;
  std::vector<std::string> names;
  for (const auto& [name, curve] : table.intensities) {
    // Empty cells (NaN: not read) are left out, and the line is broken there.
    double peak = -1.0;
    for (double v : curve)
      if (std::isfinite(v)) peak = std::max(peak, v);
    if (peak < kActive) continue;
    const CurveStyle style = curveStyle(legend);
    std::vector<cv::Point> line;
    auto draw = [&] {
      stroke(image, line, style, 2);
      line.clear();
    };
    for (int f = 0; f < frames && f < static_cast<int>(curve.size()); ++f) {
      if (std::isfinite(curve[f]))
        line.emplace_back(xAt(f), yAt(curve[f]));
      else
        draw();
    }
    draw();
    names.push_back(name);
    ++legend;
  }
  // The legend beside the plot, its rows closer where many AUs were active, and the
  // no-face shading's own entry where there is any.
  const bool noFace = std::find(table.success.begin(), table.success.end(), false) != table.success.end();
  const int rows = legend + (noFace ? 1 : 0);
  const int pitch = std::clamp((plot.height - 8) / std::max(1, rows), 11, 22);
  const double scale = pitch >= 18 ? 0.5 : 0.38;
  const int x0 = plot.x + plot.width + 16;
  for (int k = 0; k < legend; ++k) {
    const int y = plot.y + 12 + pitch * k;
    stroke(image, {{x0, y - 4}, {x0 + 24, y - 4}}, curveStyle(k), 3);
    text(image, names[k], {x0 + 30, y}, scale, cv::Scalar(20, 20, 20));
  }
  if (noFace) {
    const int y = plot.y + 12 + pitch * legend;
    cv::rectangle(image, {x0, y - 9}, {x0 + 24, y + 1}, cv::Scalar(235, 235, 235), cv::FILLED);
    cv::rectangle(image, {x0, y - 9}, {x0 + 24, y + 1}, cv::Scalar(200, 200, 200));
    text(image, "no face", {x0 + 30, y}, scale, cv::Scalar(20, 20, 20));
  }
  if (legend == 0) text(image, "no AU above 0.5", {x0, plot.y + 12 + pitch * (noFace ? 1 : 0)}, 0.45, cv::Scalar(60, 60, 60));

  io::saveColor(path, io::fromMat(image));
}

}  // namespace facsimile::track
