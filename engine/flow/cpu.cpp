// CPU reference of Singh's two-stage optical flow.
// Singh, "Optic Flow Computation: A Unified Perspective", 1991; paper §4.2, eq. 12-21.
// The arithmetic order here is the order in shaders/compute/flow_*.comp, so the two
// backends round alike (the build disables floating-point contraction).
#include "flow/cpu.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <vector>

#include "core/image_sample.h"
#include "flow/finite_check.h"
#include "flow/shader_limits.h"

namespace facsimile::flow::cpu {

namespace {

int clampi(int v, int lo, int hi) { return std::min(std::max(v, lo), hi); }

}  // namespace

ImageF bandpassPass(const ImageF& src, const FlowParams& params, int direction, const ImageF* minuend) {
  const std::vector<float> w = gaussianWeights(params);
  const int r = params.radius;
  ImageF out(src.width, src.height);
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < src.width; ++x) {
      float sum = 0.0f;
      for (int i = -r; i <= r; ++i) {
        const int sx = direction == 0 ? clampi(x + i, 0, src.width - 1) : x;
        const int sy = direction == 0 ? y : clampi(y + i, 0, src.height - 1);
        sum += w[std::abs(i)] * src.at(sx, sy);
      }
      out.at(x, y) = minuend ? minuend->at(x, y) - sum : sum;
    }
  }
  return out;
}

ImageF bandpass(const ImageF& gray, const FlowParams& params) {
  const ImageF l1 = bandpassPass(bandpassPass(gray, params, 0, nullptr), params, 1, nullptr);
  return bandpassPass(bandpassPass(l1, params, 0, nullptr), params, 1, &l1);
}

ImageF downsample(const ImageF& image) {
  static constexpr float kBinomial[5] = {1.0f / 16, 4.0f / 16, 6.0f / 16, 4.0f / 16, 1.0f / 16};
  ImageF out((image.width + 1) / 2, (image.height + 1) / 2);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      float sum = 0.0f;
      for (int j = -2; j <= 2; ++j) {
        const int sy = clampi(2 * y + j, 0, image.height - 1);
        float row = 0.0f;
        for (int i = -2; i <= 2; ++i) row += kBinomial[i + 2] * image.at(clampi(2 * x + i, 0, image.width - 1), sy);
        sum += kBinomial[j + 2] * row;
      }
      out.at(x, y) = sum;
    }
  }
  return out;
}

ImageF warp(const ImageF& src, const ImageF& flow) {
  ImageF out(src.width, src.height);
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x)
      out.at(x, y) =
          sampleBilinear(src, static_cast<float>(x) + flow.at(x, y, 0), static_cast<float>(y) + flow.at(x, y, 1));
  return out;
}

namespace {

// A column of eq. 12's window (rows y-n..y+n at column xc) summed the way the
// shader sums it (flow_correlate.comp): it computes rows y and y+1 together, y even,
// and their windows share the 2n rows between the first and the last, so a column's
// sum is those shared rows, summed in order, with the row of its own before them
// (y even) or after (y odd). `term(xc, r)` is the column's value at row r.
template <typename Term>
float pairedColumn(const Term& term, int xc, int y, int n) {
  const int pair = y - (y & 1);
  float shared = 0.0f;
  for (int r = pair - n + 1; r <= pair + n; ++r) shared += term(xc, r);
  return (y & 1) == 0 ? term(xc, y - n) + shared : shared + term(xc, y + n);
}

}  // namespace

Correlation correlate(const ImageF& bp1, const ImageF& bp2, const ImageF* prior, const FlowParams& params) {
  const int w = bp1.width, h = bp1.height, n = params.n, N = params.N;
  const int side = 2 * N + 1;
  Correlation out{ImageF(w, h, 2), ImageF(w, h, kCovarianceChannels)};
  std::vector<float> energy(static_cast<size_t>(side) * side);
  std::vector<float> byColumn(side), byRow(side);
  // Band-passes with replicate borders, at unclamped positions.
  auto b1 = [&](int x, int y) { return bp1.at(clampi(x, 0, w - 1), clampi(y, 0, h - 1)); };
  auto b2 = [&](int x, int y) { return bp2.at(clampi(x, 0, w - 1), clampi(y, 0, h - 1)); };
  // The self-energy's term at (xc, r): the squared differences to the next pixel
  // along the row and down the column.
  auto rise = [&](int xc, int r) {
    const float c = b1(xc, r);
    const float dx = c - b1(xc + 1, r), dy = c - b1(xc, r + 1);
    return dx * dx + dy * dy;
  };

  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      // Eq. 13's k: fixed, or normalised per pixel.
      float k = params.k;
      if (params.response == Response::Relative) {
        // The window's own SSD at a one-pixel shift (mean of x and y): the energy
        // rise a match one pixel off the peak shows on this texture; by columns.
        float selfEnergy = 0.0f;
        for (int i = -n; i <= n; ++i) selfEnergy += pairedColumn(rise, x + i, y, n);
        k = params.kappa / std::max(0.5f * selfEnergy + noiseEnergy(params), shader::kEnergyFloor);
      }

      // Eq. 12: SSD between the window at x in frame t and the window displaced by
      // (u,v), summed column by column (pairedColumn); v outer, u inner; and the
      // least energy.
      float eMin = shader::kHugeEnergy;
      for (int v = -N; v <= N; ++v) {
        for (int u = -N; u <= N; ++u) {
          auto squared = [&](int xc, int r) {
            const float d = b1(xc, r) - b2(xc + u, r + v);
            return d * d;
          };
          float e = 0.0f;
          for (int i = -n; i <= n; ++i) e += pairedColumn(squared, x + i, y, n);
          energy[(v + N) * side + u + N] = e;
          eMin = std::min(eMin, e);
        }
      }
      if (params.response == Response::Singh) k = shader::kSinghLogResponse / std::max(eMin, shader::kEnergyFloor);

      // Eq. 13-15. Responses are taken as exp(-k (Ec - min Ec)): a common factor
      // that eq. 14-15 divide out, and that keeps exp from underflowing for a large
      // k. Σ Rc is kept per search column and per search row, which gives the
      // moments in u and in v; Σ Rc·u·v is summed over every displacement.
      std::fill(byColumn.begin(), byColumn.end(), 0.0f);
      std::fill(byRow.begin(), byRow.end(), 0.0f);
      float suv = 0.0f;
      const float k2 = k * shader::kLog2E;  // exp(-k·ΔE) = 2^(-k·log2(e)·ΔE) (flowExp2)
      for (int v = -N; v <= N; ++v) {
        for (int u = -N; u <= N; ++u) {
          const float exponent = k2 * (energy[(v + N) * side + u + N] - eMin);
          const float r = shader::flowExp2(-exponent);
          byColumn[u + N] += r;
          byRow[v + N] += r;
          if (u != 0 && v != 0) suv += r * static_cast<float>(u * v);
        }
      }
      float sr = 0.0f, su = 0.0f, suu = 0.0f, sv = 0.0f, svv = 0.0f;
      for (int t = 0; t < side; ++t) {
        const float f = static_cast<float>(t - N);
        sr += byColumn[t];
        su += f * byColumn[t];
        suu += (f * f) * byColumn[t];
        sv += f * byRow[t];
        svv += (f * f) * byRow[t];
      }
      const float mu = su / sr, mv = sv / sr;
      out.ucc.at(x, y, 0) = prior ? prior->at(x, y, 0) + mu : mu;
      out.ucc.at(x, y, 1) = prior ? prior->at(x, y, 1) + mv : mv;
      // A covariance, so |sxy| ≤ √(sxx·syy): the moments' rounding can break that
      // where the response is one sharp peak (a large κ), and a matrix that is not
      // positive semi-definite makes eq. 21's inverse blow up.
      const float sxx = std::max(suu / sr - mu * mu, 0.0f), syy = std::max(svv / sr - mv * mv, 0.0f);
      const float bound = std::sqrt(sxx * syy);
      out.scc.at(x, y, 0) = sxx;
      out.scc.at(x, y, 1) = std::min(std::max(suv / sr - mu * mv, -bound), bound);
      out.scc.at(x, y, 2) = syy;
    }
  }
  return out;
}

FlowField propagate(const Correlation& c, const FlowParams& params) {
  const int w = c.ucc.width, h = c.ucc.height;
  const float scale = propagationScale(params), eps = params.eps;

  ImageF current = c.ucc;
  FlowField out{c.ucc, ImageF(w, h, kCovarianceChannels)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      out.covariance.at(x, y, 0) = c.scc.at(x, y, 0) + eps;
      out.covariance.at(x, y, 1) = c.scc.at(x, y, 1);
      out.covariance.at(x, y, 2) = c.scc.at(x, y, 2) + eps;
    }

  for (int it = 0; it < params.iterations; ++it) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        // Eq. 16-17: the neighbourhood's mean and covariance under Table 1's weights,
        // as the shader sums them (flow_propagate.comp): the weights are
        // (1 2 1)ᵀ(1 2 1), so each neighbour column is summed down first, a + 2m + b
        // as (a + b) + (m + m), then the three columns across the same way; the
        // covariance from the raw second moments, Σ w·q qᵀ / Σ w - Un Unᵀ (in floats
        // that loses about |U|²·2⁻²², 2e-4 px² for a 30-px flow, below ε; clamped at
        // 0 on the diagonal). Channels: u, v, u², uv, v².
        auto channels = [&](int qx, int qy) {
          const float u = current.at(clampi(qx, 0, w - 1), clampi(qy, 0, h - 1), 0);
          const float v = current.at(clampi(qx, 0, w - 1), clampi(qy, 0, h - 1), 1);
          return std::array<float, 5>{u, v, u * u, u * v, v * v};
        };
        auto binomial = [](const std::array<float, 5>& a, const std::array<float, 5>& m,
                           const std::array<float, 5>& b) {
          std::array<float, 5> s{};
          for (int k = 0; k < 5; ++k) s[k] = (a[k] + b[k]) + (m[k] + m[k]);
          return s;
        };
        std::array<std::array<float, 5>, 3> column{};
        for (int i = -1; i <= 1; ++i)
          column[i + 1] = binomial(channels(x + i, y - 1), channels(x + i, y), channels(x + i, y + 1));
        std::array<float, 5> sum = binomial(column[0], column[1], column[2]);
        if (!params.maskCentre) {
          const std::array<float, 5> centre = channels(x, y);
          for (int k = 0; k < 5; ++k) {
            const float twice = centre[k] + centre[k];
            sum[k] = sum[k] - (twice + twice);
          }
        }
        // Sn a covariance too: its off-diagonal bounded by its diagonal (the raw
        // moments lose about |U|²·2⁻²² each, more than a small ε for a large flow).
        const float nu = sum[0] * scale, nv = sum[1] * scale;
        const float vxx = std::max(sum[2] * scale - nu * nu, 0.0f), vyy = std::max(sum[4] * scale - nv * nv, 0.0f);
        const float bound = std::sqrt(vxx * vyy);
        const float nxx = vxx + eps, nxy = std::min(std::max(sum[3] * scale - nu * nv, -bound), bound), nyy = vyy + eps;

        // Eq. 21 in the form U = Ucc + Scc (Scc + Sn)⁻¹ (Un - Ucc), which equals
        // [Scc⁻¹ + Sn⁻¹]⁻¹ [Scc⁻¹ Ucc + Sn⁻¹ Un] with one 2×2 inverse instead of three.
        const float cxx = c.scc.at(x, y, 0) + eps, cxy = c.scc.at(x, y, 1), cyy = c.scc.at(x, y, 2) + eps;
        const float sxx = cxx + nxx, sxy = cxy + nxy, syy = cyy + nyy;
        // Both terms positive semi-definite plus ε·I each: det ≥ ε·(sxx + syy) exactly,
        // and the floor holds it there against rounding.
        const float inverseDet = 1.0f / std::max(sxx * syy - sxy * sxy, eps * (sxx + syy));
        const float ixx = syy * inverseDet, ixy = -sxy * inverseDet, iyy = sxx * inverseDet;
        // G = Scc (Scc + Sn)⁻¹
        const float g00 = cxx * ixx + cxy * ixy, g01 = cxx * ixy + cxy * iyy;
        const float g10 = cxy * ixx + cyy * ixy, g11 = cxy * ixy + cyy * iyy;
        const float uu = c.ucc.at(x, y, 0), uv = c.ucc.at(x, y, 1);
        const float du = nu - uu, dv = nv - uv;
        out.flow.at(x, y, 0) = uu + (g00 * du + g01 * dv);
        out.flow.at(x, y, 1) = uv + (g10 * du + g11 * dv);
        // Combined covariance Scc - G·Scc = (Scc⁻¹ + Sn⁻¹)⁻¹, symmetrised.
        const float pxx = cxx - (g00 * cxx + g01 * cxy);
        const float pxy = cxy - (g00 * cxy + g01 * cyy);
        const float pyx = cxy - (g10 * cxx + g11 * cxy);
        const float pyy = cyy - (g10 * cxy + g11 * cyy);
        out.covariance.at(x, y, 0) = pxx;
        out.covariance.at(x, y, 1) = 0.5f * (pxy + pyx);
        out.covariance.at(x, y, 2) = pyy;
      }
    }
    current = out.flow;
  }
  return out;
}

ImageF flowBetween(const ImageF& toFrom, const ImageF& toTo) {
  ImageF out(toFrom.width, toFrom.height, 2);
  for (int y = 0; y < toFrom.height; ++y)
    for (int x = 0; x < toFrom.width; ++x) {
      const float sx = static_cast<float>(x) - toFrom.at(x, y, 0), sy = static_cast<float>(y) - toFrom.at(x, y, 1);
      for (int c = 0; c < 2; ++c) out.at(x, y, c) = sampleBilinear(toTo, sx, sy, c) - sampleBilinear(toFrom, sx, sy, c);
    }
  return out;
}

ImageF upsample(const ImageF& coarse, int width, int height, float offsetX, float offsetY) {
  ImageF out(width, height, 2);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 2; ++c)
        out.at(x, y, c) = 2.0f * sampleBilinear(coarse, 0.5f * static_cast<float>(x) + offsetX,
                                                0.5f * static_cast<float>(y) + offsetY, c);
  return out;
}

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }
}  // namespace

std::vector<ImageF> bandpassPyramid(const ImageF& gray, const FlowParams& params) {
  std::vector<ImageF> bp;
  ImageF level = gray;
  for (int l = 0; l < params.levels; ++l) {
    if (l > 0) level = downsample(level);
    bp.push_back(bandpass(level, params));
  }
  return bp;
}

FlowField flowFromPyramids(const std::vector<ImageF>& bp1, const std::vector<ImageF>& bp2, const FlowParams& params,
                           FlowTrace* trace, StageTimes* times, std::span<const std::pair<int, int>> origins,
                           const ImageF* refine) {
  StageTimes spent;
  FlowField result;
  if (refine) result.flow = *refine;
  Correlation correlation;
  for (int l = refine ? 0 : params.levels - 1; l >= 0; --l) {
    auto t0 = Clock::now();
    if (!result.flow.empty() && !refine) {
      float dx = 0.0f, dy = 0.0f;  // level l's origin in level l+1, less x/2
      if (!origins.empty()) {
        dx = 0.5f * static_cast<float>(origins[l].first) - origins[l + 1].first;
        dy = 0.5f * static_cast<float>(origins[l].second) - origins[l + 1].second;
      }
      result.flow = upsample(result.flow, bp1[l].width, bp1[l].height, dx, dy);
    }
    spent.warp += since(t0);
    const FlowParams at = levelParams(params, l, refine != nullptr);
    for (int pass = 0; pass < params.warps; ++pass) {
      t0 = Clock::now();
      if (result.flow.empty()) {
        correlation = correlate(bp1[l], bp2[l], nullptr, at);
      } else {
        const ImageF warped = warp(bp2[l], result.flow);
        spent.warp += since(t0);
        t0 = Clock::now();
        correlation = correlate(bp1[l], warped, &result.flow, at);
      }
      spent.correlation += since(t0);
      t0 = Clock::now();
      result = propagate(correlation, at);
      spent.propagation += since(t0);
    }
  }
  if (trace) *trace = {bp1[0], bp2[0], correlation};
  if (times) {
    times->warp += spent.warp;
    times->correlation += spent.correlation;
    times->propagation += spent.propagation;
    times->valid = true;
  }
  checkFinite(result, "CPU");
  return result;
}

FlowField computeFlow(const ImageF& gray1, const ImageF& gray2, const FlowParams& params, FlowTrace* trace,
                      StageTimes* times) {
  validate(params);
  checkFramePair(gray1, gray2, params);
  StageTimes spent;
  const auto t0 = Clock::now();
  const std::vector<ImageF> bp1 = bandpassPyramid(gray1, params), bp2 = bandpassPyramid(gray2, params);
  spent.bandpass = since(t0);
  FlowField result = flowFromPyramids(bp1, bp2, params, trace, &spent);
  if (times) *times = spent;
  return result;
}

}  // namespace facsimile::flow::cpu
