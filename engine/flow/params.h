// FlowParams — every knob of Singh's two-stage optical flow (paper §4.2, DESIGN §1),
// in one struct that both backends (flow/cpu.h, flow/gpu.h) take, with its presets:
//
//   paper      exactly the paper's values and DESIGN's decisions: n=1, N=4, k=1e-4,
//              σ=1 radius 3, Table 1 mask with its centre, ε=1e-3, K=3, one level.
//              The reference other implementations are checked against: keep it so.
//   facsimile  the same stages made accurate on real motion (params.cpp gives the
//              measurement behind each value): a response relative to the window's
//              own texture, a coarse-to-fine pyramid with warping.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace facsimile {
struct ImageF;
}

namespace facsimile::flow {

// How stage 1 turns SSD energies into responses Rc = exp(-k·Ec) (eq. 13).
enum class Response {
  Fixed,     // k as given (the paper: 1e-4 on 0..255 band-passed intensities)
  Singh,     // per pixel k = -ln(0.95) / min Ec: the best match has response 0.95
  Relative,  // per pixel k = kappa / (window's one-pixel self-energy + noise energy):
             // invariant to image contrast
};

struct FlowParams {
  // Band-pass (§4.2.1): BP = G*I - G*G*I, G a separable Gaussian.
  float sigma = 1.0f;
  int radius = 3;

  // Stage 1, correlation (eq. 12-15).
  int n = 1;       // window (2n+1)²
  int N = 4;       // search (2N+1)²: at most N px per frame per level
  Response response = Response::Fixed;
  float k = 1e-4f;      // Response::Fixed
  float kappa = 1.0f;   // Response::Relative
  float noise = 1.0f;   // Response::Relative: image noise σ (grey levels of the band-pass)

  // Stage 2, propagation (eq. 16-21).
  int iterations = 3;   // K Jacobi iterations of eq. 21 (at the finest level)
  int coarseIterations = -1;  // K at the coarser pyramid levels; -1: the same as `iterations`
  // A chained flow (FlowRequest::via) is refined at full resolution only, from the
  // flow between two flows that went through the whole pyramid: its own search N
  // and K. -1: `N`, `iterations`.
  int chainedSearch = -1;
  int chainedIterations = -1;
  float eps = 1e-3f;    // ε·I added to every covariance before inversion (px²)
  bool maskCentre = true;  // Table 1's centre weight 4/16 takes part in eq. 16-17

  // Coarse-to-fine (not in the paper): pyramid levels and, per level, how many times
  // the second image is warped by the current flow and both stages rerun on the residual.
  int levels = 1;
  int warps = 1;

  bool operator==(const FlowParams&) const = default;
};

// The named presets; throws InputError naming the preset and the known ones.
FlowParams preset(std::string_view name);

// The names --set accepts, in the order help texts list them.
inline constexpr const char* kParameterNames =
    "n, N, k, kappa, noise, sigma, radius, iterations, coarse_iterations, chained_search, chained_iterations, eps, "
    "response, centre, levels, warps";

// Applies "name=value,name=value" overrides, by the names of kParameterNames (K is
// also accepted for iterations, center for centre). Throws InputError for an unknown
// name, a malformed value or one outside its range.
void applyOverrides(FlowParams& params, std::string_view overrides);

// Throws InputError if any field is out of the range both backends support.
void validate(const FlowParams& params);

// Smallest frame both stages can work on at full resolution (band-pass plus window
// plus search must fit), and at the coarsest pyramid level.
int minimumFrameSide(const FlowParams& params);

std::string describe(const FlowParams& params);  // one line, all fields
std::string responseName(Response response);

// K at pyramid level `level` (0 = full resolution); a chained flow's (its one level, 0).
int iterationsAt(const FlowParams& params, int level, bool chained = false);
// What both stages use at `level` (a chained flow's: at 0): `params` with that
// level's K as `iterations`, and a chained flow's own search as `N`.
FlowParams levelParams(const FlowParams& params, int level, bool chained = false);
// Table 1's mask for eq. 16-17's weighted mean and covariance is (1 2 1)ᵀ(1 2 1),
// its centre zeroed when !maskCentre, normalised to sum 1: the weights sum to 16
// (12 without the centre), and this is their sum's inverse, which the stages
// multiply the weighted sums by (flow::cpu::propagate).
float propagationScale(const FlowParams& params);
// Expected SSD of a window of pure noise, (2n+1)²·2·noise²: added to the
// self-energy of Response::Relative so that a flat, textureless window gets a flat
// response (large Scc), not a sharp one on its noise.
float noiseEnergy(const FlowParams& params);
// Band-pass Gaussian weights[|i|] for i = 0..radius, normalised over -radius..radius.
std::vector<float> gaussianWeights(const FlowParams& params);


// Largest frames the flow accepts (as a .flo file may hold).
constexpr int kMaxFrameSide = 32768;
constexpr long long kMaxFramePixels = 1LL << 28;

// Throws InputError unless both frames are single-channel, equal in size, at least
// minimumFrameSide() and at most kMaxFrameSide on each side, and kMaxFramePixels in all.
void checkFramePair(const ImageF& gray1, const ImageF& gray2, const FlowParams& params);

}  // namespace facsimile::flow
