#include "flow/params.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/image.h"
#include "flow/shader_limits.h"

namespace facsimile::flow {

namespace {

FlowParams paperPreset() { return FlowParams{}; }

// The facsimile preset. Each departure from the paper was measured with the GPU
// backend (bit-identical to the CPU reference) on real images — a Megamind face crop
// and RubberWhale — warped by six known motions each: translations of 0.3 to 12 px,
// affine, planar; mean EPE over the frame less an 8-px border (the paper preset: 5.24
// px, no better than zero flow). The final values are pinned, with seven motions per
// image, by tests/cpu/flow_accuracy_test.cpp. In the order the changes were found:
//  - Response::Relative: with k = 1e-4 the band-passed responses are within a few
//    percent of each other and eq. 14 returns the centre of the search area. k scaled
//    per pixel by the window's own one-pixel self-energy keeps the response peaked on
//    any contrast (k = kappa / energy spread was misled by the heavy tail of energies
//    at strong edges: 3.8 px).
//  - n = 3: a 7×7 window steadies the estimate on weak texture (one level: 0.71 →
//    0.55 px, with σ = 2).
//  - levels: the pyramid lets a small search follow large motions; 4 levels with
//    N = 2 follow 2·(1+2+4+8) = 30 px, and a smaller search offers fewer false
//    matches than N = 4 (3 levels, N = 4: 0.253 px; N = 3: 0.223; 4 levels, N = 2: 0.211).
//  - propagation is what fills weakly textured skin, and it is most of the time:
//    40 iterations at every level gave 0.161 px in 57 ms of stage 2 on lavapipe,
//    against Farnebäck's ~40 ms for the whole flow. 6 at full resolution and 18
//    above (multiples of the 3 steps one dispatch fuses) keep 0.229 px in 17 ms
//    (10/10: 0.244 px, 20 ms; 5/25: 0.219, 20 ms; 10/40: 0.189, 30 ms).
//  - kappa 2.5, σ = 1.5 (radius 5): once the search is small the response can be
//    softer (kappa 4: 0.211 → 2: 0.159) and the band narrower (σ 2 → 1.5: 0.140).
//  - warps 1: re-warping at the same level re-used noisy flow and made it worse
//    (0.498 → 0.537 px); noise 0: a noise energy in the normalisation flattened real
//    texture too (noise 0.05: 0.159 → 0.183 px).
//  - chained_search 1, chained_iterations 3: the tracker's step flow is chained
//    (FlowRequest::via): it starts from the flow between two anchor flows that went
//    through the whole pyramid, stage 2 included, and is refined at full resolution
//    only, where the residual motion is a fraction of a pixel. Measured against the
//    exact flows of tests/support/region_sequence.h's 60-frame script (mean EPE on
//    the face, every step): through the pyramid as a pair 0.175 px; chained with
//    N = 2 and 6 steps 0.089 (3: 0.099); N = 1 and 3 steps 0.069 (6: 0.064, 0: 0.087);
//    a 5×5 window instead of 7×7 was worse with either search (N = 1, 3 steps:
//    0.080). A 3×3 search is 9 responses a pixel, not 25. The AUs, read from the
//    anchor flows' shapes, do not depend on it. tests/gpu/flow_slots_test.cpp pins
//    the pair, N = 2 with 6 steps, and the preset in that order, and the chained
//    step's grey-level residual on a Megamind face.
FlowParams facsimilePreset() {
  FlowParams p;
  p.response = Response::Relative;
  p.kappa = 2.5f;
  p.noise = 0.0f;
  p.sigma = 1.5f;
  p.radius = 5;
  p.n = 3;
  p.N = 2;
  p.levels = 4;
  p.iterations = 6;
  p.coarseIterations = 18;
  p.chainedSearch = 1;
  p.chainedIterations = 3;
  return p;
}

template <typename T>
T parseNumber(std::string_view name, std::string_view text) {
  T value{};
  const auto* begin = text.data();
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (ec != std::errc() || ptr != end)
    throw InputError("--set " + std::string(name) + "=" + std::string(text) + ": not a valid number");
  return value;
}

bool parseBool(std::string_view name, std::string_view text) {
  if (text == "1" || text == "true" || text == "on") return true;
  if (text == "0" || text == "false" || text == "off") return false;
  throw InputError("--set " + std::string(name) + "=" + std::string(text) + ": expected 0/1, true/false or on/off");
}

Response parseResponse(std::string_view text) {
  if (text == "fixed") return Response::Fixed;
  if (text == "singh") return Response::Singh;
  if (text == "relative") return Response::Relative;
  throw InputError("--set response=" + std::string(text) + ": expected fixed, singh or relative");
}

void requireRange(bool ok, std::string_view name, const std::string& range) {
  if (!ok) throw InputError("flow parameter " + std::string(name) + " out of range: expected " + range);
}

}  // namespace

FlowParams preset(std::string_view name) {
  if (name == "paper") return paperPreset();
  if (name == "facsimile") return facsimilePreset();
  throw InputError("unknown preset '" + std::string(name) + "' (known: paper, facsimile)");
}


void applyOverrides(FlowParams& p, std::string_view overrides) {
  size_t start = 0;
  while (start <= overrides.size()) {
    size_t comma = overrides.find(',', start);
    if (comma == std::string_view::npos) comma = overrides.size();
    const std::string_view item = overrides.substr(start, comma - start);
    start = comma + 1;
    if (item.empty()) {
      if (comma == overrides.size()) break;
      throw InputError("--set '" + std::string(overrides) + "': empty item between commas");
    }
    const size_t eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0 || eq + 1 == item.size())
      throw InputError("--set '" + std::string(item) + "': expected name=value");
    const std::string_view name = item.substr(0, eq);
    const std::string_view value = item.substr(eq + 1);
    if (name == "n") p.n = parseNumber<int>(name, value);
    else if (name == "N") p.N = parseNumber<int>(name, value);
    else if (name == "k") p.k = parseNumber<float>(name, value);
    else if (name == "kappa") p.kappa = parseNumber<float>(name, value);
    else if (name == "noise") p.noise = parseNumber<float>(name, value);
    else if (name == "sigma") p.sigma = parseNumber<float>(name, value);
    else if (name == "radius") p.radius = parseNumber<int>(name, value);
    else if (name == "iterations" || name == "K") p.iterations = parseNumber<int>(name, value);
    else if (name == "coarse_iterations") p.coarseIterations = parseNumber<int>(name, value);
    else if (name == "chained_search") p.chainedSearch = parseNumber<int>(name, value);
    else if (name == "chained_iterations") p.chainedIterations = parseNumber<int>(name, value);
    else if (name == "eps") p.eps = parseNumber<float>(name, value);
    else if (name == "response") p.response = parseResponse(value);
    else if (name == "centre" || name == "center") p.maskCentre = parseBool(name, value);
    else if (name == "levels") p.levels = parseNumber<int>(name, value);
    else if (name == "warps") p.warps = parseNumber<int>(name, value);
    else
      throw InputError("--set: unknown flow parameter '" + std::string(name) + "' (known: " + kParameterNames + ")");
    try {
      validate(p);
    } catch (const InputError& e) {
      throw InputError("--set " + std::string(item) + ": " + e.what());
    }
    if (comma == overrides.size()) break;
  }
}

void validate(const FlowParams& p) {
  requireRange(std::isfinite(p.sigma) && p.sigma >= 0.3f && p.sigma <= 4.0f, "sigma", "0.3..4");
  requireRange(p.radius >= 1 && p.radius <= shader::kMaxRadius, "radius", "1.." + std::to_string(shader::kMaxRadius));
  requireRange(p.n >= 0 && p.n <= shader::kMaxN, "n", "0.." + std::to_string(shader::kMaxN));
  requireRange(p.N >= 1 && p.N <= shader::kMaxSearch, "N", "1.." + std::to_string(shader::kMaxSearch));
  requireRange(std::isfinite(p.k) && p.k > 0.0f && p.k <= 1e3f, "k", "(0, 1000]");
  requireRange(std::isfinite(p.kappa) && p.kappa > 0.0f && p.kappa <= 1e3f, "kappa", "(0, 1000]");
  requireRange(std::isfinite(p.noise) && p.noise >= 0.0f && p.noise <= 100.0f, "noise", "0..100");
  requireRange(p.iterations >= 0 && p.iterations <= 100, "iterations", "0..100");
  requireRange(p.coarseIterations >= -1 && p.coarseIterations <= 100, "coarse_iterations", "-1..100 (-1: as iterations)");
  requireRange(p.chainedSearch == -1 || (p.chainedSearch >= 1 && p.chainedSearch <= shader::kMaxSearch),
               "chained_search", "1.." + std::to_string(shader::kMaxSearch) + " or -1 (as N)");
  requireRange(p.chainedIterations >= -1 && p.chainedIterations <= 100, "chained_iterations",
               "-1..100 (-1: as iterations)");
  requireRange(std::isfinite(p.eps) && p.eps >= 1e-6f && p.eps <= 100.0f, "eps", "1e-6..100");
  requireRange(p.levels >= 1 && p.levels <= 6, "levels", "1..6");
  requireRange(p.warps >= 1 && p.warps <= 8, "warps", "1..8");
}

int minimumFrameSide(const FlowParams& p) {
  validate(p);  // the shift below needs levels in range
  // Band-pass kernel and correlation window plus search must fit inside the coarsest level.
  const int atLevel = std::max(2 * p.radius + 1, 2 * (p.n + p.N) + 1);
  return atLevel << (p.levels - 1);
}

std::string responseName(Response r) {
  switch (r) {
    case Response::Fixed: return "fixed";
    case Response::Singh: return "singh";
    case Response::Relative: return "relative";
  }
  return "?";
}

std::string describe(const FlowParams& p) {
  std::ostringstream s;
  s << "sigma=" << p.sigma << " radius=" << p.radius << " n=" << p.n << " N=" << p.N
    << " response=" << responseName(p.response);
  if (p.response == Response::Fixed) s << " k=" << p.k;
  if (p.response == Response::Relative) s << " kappa=" << p.kappa << " noise=" << p.noise;
  s << " iterations=" << p.iterations;
  if (p.levels > 1) s << " coarse_iterations=" << iterationsAt(p, 1);
  s << " chained_search=" << levelParams(p, 0, true).N << " chained_iterations=" << iterationsAt(p, 0, true);
  s << " eps=" << p.eps << " centre=" << (p.maskCentre ? 1 : 0)
    << " levels=" << p.levels << " warps=" << p.warps;
  return s.str();
}

float propagationScale(const FlowParams& p) {
  // Table 1: 1/16 2/16 1/16 / 2/16 4/16 2/16 / 1/16 2/16 1/16.
  return p.maskCentre ? 1.0f / 16.0f : 1.0f / 12.0f;
}

int iterationsAt(const FlowParams& p, int level, bool chained) {
  if (chained && p.chainedIterations >= 0) return p.chainedIterations;
  return level == 0 || p.coarseIterations < 0 ? p.iterations : p.coarseIterations;
}

FlowParams levelParams(const FlowParams& p, int level, bool chained) {
  FlowParams at = p;
  at.iterations = iterationsAt(p, level, chained);
  if (chained && p.chainedSearch > 0) at.N = p.chainedSearch;
  return at;
}

float noiseEnergy(const FlowParams& p) {
  const float side = static_cast<float>(2 * p.n + 1);
  return side * side * 2.0f * p.noise * p.noise;
}

std::vector<float> gaussianWeights(const FlowParams& p) {
  std::vector<float> w(p.radius + 1);
  double sum = 0.0;
  for (int i = 0; i <= p.radius; ++i) {
    w[i] = static_cast<float>(std::exp(-0.5 * i * i / (static_cast<double>(p.sigma) * p.sigma)));
    sum += (i == 0 ? 1.0 : 2.0) * w[i];
  }
  for (float& x : w) x = static_cast<float>(x / sum);
  return w;
}

void checkFramePair(const ImageF& a, const ImageF& b, const FlowParams& params) {
  auto dims = [](const ImageF& i) { return std::to_string(i.width) + "x" + std::to_string(i.height); };
  if (a.channels != 1 || b.channels != 1) throw InputError("flow frames must be single-channel grey images");
  if (a.width != b.width || a.height != b.height)
    throw InputError("the two frames differ in size: " + dims(a) + " and " + dims(b));
  // The same limits as a .flo file (flow_io.cpp), checked before any work: the
  // shaders index pixels with 32-bit ints and dispatch one group row per few rows.
  if (a.width > kMaxFrameSide || a.height > kMaxFrameSide ||
      static_cast<long long>(a.width) * a.height > kMaxFramePixels)
    throw InputError("frames of " + dims(a) + " are too large: at most " + std::to_string(kMaxFrameSide) +
                     " px a side and " + std::to_string(kMaxFramePixels) + " pixels");
  const int side = minimumFrameSide(params);
  if (a.width < side || a.height < side)
    throw InputError("frames of " + dims(a) + " are too small: with these parameters (band-pass radius " +
                     std::to_string(params.radius) + ", window n=" + std::to_string(params.n) + ", search N=" +
                     std::to_string(params.N) + ", " + std::to_string(params.levels) +
                     " levels) each side needs at least " + std::to_string(side) + " px");
}

}  // namespace facsimile::flow
