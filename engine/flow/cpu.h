// The CPU reference of Singh's two-stage flow (Singh 1991; paper §4.2, eq. 12-21).
// One plain free function per stage, named as the compute shaders that mirror them
// (shaders/compute/flow_<stage>.comp); same parameters, same arithmetic order, so
// the GPU backend can be checked against it stage by stage.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "core/image.h"
#include "flow/params.h"
#include "flow/types.h"

namespace facsimile::flow::cpu {

// One separable Gaussian pass (direction 0: rows, 1: columns); with `minuend`,
// returns minuend - blur(src). Replicate borders.
ImageF bandpassPass(const ImageF& src, const FlowParams& params, int direction, const ImageF* minuend);
// §4.2.1: BP = G*I - G*(G*I), as four separable passes.
ImageF bandpass(const ImageF& gray, const FlowParams& params);
// Pyramid step: 5×5 binomial low-pass, keep even pixels; size ceil(w/2) × ceil(h/2).
ImageF downsample(const ImageF& image);
// dst(x) = src(x + U(x)), bilinear, replicate borders.
ImageF warp(const ImageF& src, const ImageF& flow);
// Eq. 12-15 over the (2N+1)² search; with `prior`, bp2 has been warped by it and the
// returned Ucc is prior + residual mean.
Correlation correlate(const ImageF& bp1, const ImageF& bp2, const ImageF* prior, const FlowParams& params);
// Eq. 16-21: `iterations` Jacobi steps from U⁰ = Ucc.
FlowField propagate(const Correlation& correlation, const FlowParams& params);
// The flow F → T from two flows out of one frame A, A → F and A → T (a track's anchor
// flows to frames t-1 and t give the flow t-1 → t): at pixel x of F, the point of A
// that lands there is a = x - AF(x) (to first order in AF's gradient), and F → T
// there is AT(a) - AF(a); both sampled bilinear with replicate borders.
ImageF flowBetween(const ImageF& toFrom, const ImageF& toTo);
// Coarse flow to a (width × height) level: bilinear at (x/2 + offsetX, y/2 + offsetY),
// doubled; the offset places a region of interest (flow/roi.h), 0 for whole levels.
ImageF upsample(const ImageF& coarseFlow, int width, int height, float offsetX = 0.0f, float offsetY = 0.0f);

// The band-passed pyramid of one grey frame (0..255), level 0 first: downsample,
// then band-pass, `params.levels` levels.
std::vector<ImageF> bandpassPyramid(const ImageF& gray, const FlowParams& params);
// Coarse to fine from two such pyramids (of equal sizes); fills `trace` if given and
// adds stage times (correlation, propagation) to `times`. `origins`, if not empty,
// holds where each level's image starts in the whole level (a region of interest's
// crops, flow/roi.h), which places each coarse flow in the finer level. With
// `refine`, a flow at full resolution already close to the answer (FlowRequest::via),
// only level 0 runs: warped by it, stage 1 and stage 2 measure and smooth the residual,
// with a chain's search and K (levelParams(params, 0, true)).
FlowField flowFromPyramids(const std::vector<ImageF>& bp1, const std::vector<ImageF>& bp2, const FlowParams& params,
                           FlowTrace* trace = nullptr, StageTimes* times = nullptr,
                           std::span<const std::pair<int, int>> origins = {}, const ImageF* refine = nullptr);

// The whole method on two grey frames (0..255), coarse to fine; fills `trace` if given.
FlowField computeFlow(const ImageF& gray1, const ImageF& gray2, const FlowParams& params, FlowTrace* trace = nullptr,
                      StageTimes* times = nullptr);

}  // namespace facsimile::flow::cpu
