// Issue 21: no NaN or Inf leaves the flow stages unnoticed. flow/finite_check.h's
// check where a flow is produced; the CPU stages kept finite by parameters in range
// that drove them to NaN (a response sharp enough to be one peak, with a tiny ε:
// eq. 21's 2×2 inverse of matrices that rounding had left not positive definite,
// and then a warp by the NaN flow that read outside the image); sampleBilinear on a
// NaN coordinate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/image_sample.h"
#include "flow/cpu.h"
#include "flow/finite_check.h"
#include "flow/params.h"
#include "flow/synthetic.h"

using namespace facsimile;
using namespace facsimile::flow;

namespace {

bool allFinite(const ImageF& image) {
  for (float v : image.data)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

TEST(FlowFinite, TheCheckNamesTheBackendAndTheCount) {
  FlowField field{ImageF(8, 4, 2, 0.0f), ImageF(8, 4, kCovarianceChannels, 1.0f)};
  EXPECT_NO_THROW(checkFinite(field, "CPU"));
  field.flow.at(3, 2, 1) = std::numeric_limits<float>::quiet_NaN();
  field.covariance.at(5, 1, 0) = std::numeric_limits<float>::infinity();
  try {
    checkFinite(field, "GPU");
    FAIL() << "a NaN flow passed";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("GPU"), std::string::npos) << what;
    EXPECT_NE(what.find("1 flow"), std::string::npos) << what;
    EXPECT_NE(what.find("1 covariance"), std::string::npos) << what;
    EXPECT_NE(what.find("of 32"), std::string::npos) << what;
  }
}

// κ = 1000 and ε = 1e-6 are in range; the CPU backend died with SIGSEGV on them.
TEST(FlowFinite, ASharpResponseWithATinyEpsilonStaysFinite) {
  FlowParams params = preset("facsimile");
  applyOverrides(params, "kappa=1000,eps=1e-6");
  const ImageF texture = makeTexture(160, 120, 7);
  for (const Motion& motion : {Motion::translation(3.5, -2.0), Motion::affine(1.06, 0.02, -0.03, 0.97, 1.0, 2.0, 80, 60)}) {
    SCOPED_TRACE(motion.describe());
    const WarpedPair pair = warpPair(texture, motion);
    FlowField flow;
    ASSERT_NO_THROW(flow = cpu::computeFlow(pair.frame1, pair.frame2, params));
    EXPECT_TRUE(allFinite(flow.flow));
    EXPECT_TRUE(allFinite(flow.covariance));
  }
}

TEST(FlowFinite, SamplingANanCoordinateReadsInsideTheImage) {
  ImageF image(4, 3, 1, 0.0f);
  image.at(0, 0) = 7.0f;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(sampleBilinear(image, nan, nan), 7.0f);
  EXPECT_EQ(sampleBilinear(image, -inf, 0.0f), 7.0f);
  EXPECT_EQ(sampleBilinear(image, inf, inf), image.at(3, 2));
}
