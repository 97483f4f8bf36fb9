// FACS Action Units on the 3D face (paper §3.2, DESIGN §4): a per-vertex basis at
// unit intensity, so that a face is neutral + Σ intensity·delta — what the vertex
// shader draws and what the glTF export writes as one morph target per AU target.
// deform() adds rules for combinations on top of the sum (see deform()); a glTF
// viewer applying the morph weights directly gets the plain sum.
//
// Targets are named like OpenFace's columns, zero-padded ("AU01", "AU12"), with the
// subject's left and right one-sided variants where FACS scores one-sided action
// ("AU12_L", "AU12_R"; the wink exists only as "AU46_L"/"AU46_R"). Intensity runs
// 0..1 inside (1 = FACS's strongest, "E"); the OpenFace 0..5 scale converts by
// fromOpenFaceScale (r/5). Head movements AU51-56 are not deltas: a 30° turn is far
// outside what a linear morph can do (a linearised rotation grows the head by
// 1/cos), so deform() applies them as a true rotation about a neck pivot after the
// morphs. (The glTF export writes the morphs only; a head pose over time is for
// the animation of issue 5 to carry as a node rotation.)
#pragma once

#include <glm/vec3.hpp>

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "face/face_mesh.h"

namespace facsimile::face {

struct AuTarget {
  std::string name;               // "AU12", "AU12_L", ...
  std::vector<glm::vec3> delta;   // per vertex, face units, at intensity 1
};

// One ordering deform() keeps (see deform()): upper[i] stays at least a floor above
// lower[i] along the face's up axis (y), for every i. Built with the basis.
struct MarginLimit {
  std::string name;                    // "eye_left", "eye_right", "mouth"
  int side = 0;                        // +1/-1: an eye, limited per side; 0: the mouth, as a whole
  std::vector<uint32_t> upper, lower;  // the vertex pairs
  std::vector<float> room;             // per pair: the closure it can take (neutral gap minus the floor)
  struct Mover {
    int target;                        // index into AuBasis::targets
    bool closes;                       // closes some pair (limited) rather than only opening
    std::vector<float> closure;        // per pair: the gap it takes away at unit intensity
  };
  std::vector<Mover> movers;           // the targets that move any of the pairs
};

// What deform()'s combination rules need beyond the deltas, derived from the targets
// and the mesh once, so that deform() stays a sparse sum.
struct AuCombination {
  std::vector<int> leftOf, rightOf;  // per target: its _L / _R variant, -1 if none
  std::vector<MarginLimit> limits;   // both lids, then the lips (none on a mesh without rows)
  // Per target that closes a lid and has both sides: the part of its delta on the
  // subject's left (the midline's half included, by vertexSides); delta - leftPart is
  // the right's. Empty for every other target.
  std::vector<std::vector<glm::vec3>> leftPart;
  // The triangles of skin, lids and lips (3 vertices each) and the frontal area each
  // must keep (a small fraction of its neutral area); see deform()'s last rule.
  std::vector<uint32_t> guarded;
  std::vector<float> areaFloor;
};

struct AuBasis {
  std::vector<AuTarget> targets;  // in code order, each bilateral target before its _L, _R
  AuCombination combination;      // filled by buildAuBasis / prepareAuBasis
  // Index of a target; -1 if there is none.
  [[nodiscard]] int index(std::string_view name) const;
};

// The basis of a mesh carrying the generic face's rows (genericFace(), or a fit of
// it with the same vertices): each AU's key displacements (face/au_catalog.h)
// interpolated harmonically over the rest (face/harmonic_fill.h).
AuBasis buildAuBasis(const FaceMesh& mesh);
// The basis of genericFace(), built on first use (a few milliseconds).
const AuBasis& genericAuBasis();
// Fills basis.combination from its targets and `mesh`. buildAuBasis does it; a basis
// assembled from targets read elsewhere (a .glb's morph targets) should call it once,
// or deform() derives it on every call (tens of microseconds). The lid and lip rows
// are the mesh's, or the generic face's for a mesh without rows and with the generic's
// vertex count (a .glb of ours keeps the vertex order); without rows only the first
// and last rules apply.
void prepareAuBasis(const FaceMesh& mesh, AuBasis& basis);

// Intensities by name: basis target names and the head movements "AU51".."AU56".
using AuIntensities = std::map<std::string, float>;

// Every name an AuIntensities may hold, in order: the basis targets, then AU51-56.
const std::vector<std::string>& auNames();

enum class AuScale { Unit, OpenFace };
// OpenFace's 0..5 intensity to ours: r / 5. InputError outside [0, 5].
float fromOpenFaceScale(float r);

// "AU12=0.8,AU06=0.5" (spaces allowed; "AU6" is read as "AU06"). Values on `scale`,
// returned on 0..1. InputError, one line, for an unknown name, a bad number, a
// repeated name or a value outside the scale's range.
AuIntensities parseAuList(std::string_view text, AuScale scale = AuScale::Unit);

// Head movements at unit intensity: this many degrees about the neck pivot.
inline constexpr float kHeadAngleDegrees = 30.0f;
// Roughly the atlanto-occipital joint: behind the jaw, level with the mouth.
inline constexpr glm::vec3 kNeckPivot{0.0f, -0.45f, -0.6f};

struct HeadPose {
  float yaw = 0;    // radians, + = turn to the subject's left (AU51), - = right (AU52)
  float pitch = 0;  // + = head up (AU53), - = down (AU54)
  float roll = 0;   // + = tilt to the subject's left (AU55), - = right (AU56)
};
HeadPose headPose(const AuIntensities& intensities);
// The rotation as a point transform: p' = R (p - pivot) + pivot.
glm::vec3 applyHeadPose(const HeadPose& pose, const glm::vec3& p);

// neutral + Σ intensity·delta (zero intensities skipped), then the head rotation.
// `out` must hold one position per vertex. Throws Error if the basis does not belong
// to the mesh and InputError for a name no target or head movement has.
//
// Any combination of intensities in [0, 1] gives a sound face — what a tracker
// scoring several AUs a frame needs (no lid or lip passes through its opposite, no
// triangle flips). Two rules make it so, and neither changes a combination that
// never crossed:
//  - A bilateral AU and its one-sided variants add per side and saturate: side s of
//    AU X moves at min(1, X + X_s). "AU12=1,AU12_L=1" is AU12 at 1, not a left
//    corner pulled twice as far; "AU12=0.8,AU12_L=0.5" is AU12 at 0.8 plus AU12_L at
//    0.2. Below saturation (X + X_s <= 1) it is the plain sum.
//  - Different AUs closing the same opening together are limited to closing it: for
//    each lid and for the lips, the AUs that close it (AU43 with AU45, AU06 with AU44,
//    AU24 with AU28, ...) are scaled by one common factor, the largest in [0, 1] that
//    keeps every pair of the margins at least as far apart as the single AU closing
//    it most does at full strength (for the lids: touching). Openers are not scaled.
//    The lips' pairs run from the upper vermilion border down to the lower one, so
//    AUs thinning the red together (AU23 with AU24 and AU28) are limited the same way.
//  - Last, a guard for thin wedges at the eye and mouth corners, which several
//    sideways motions together can shear over: if a triangle of skin, lid or lip
//    would keep less than 2% of its neutral frontal area, the AU motion is scaled
//    back by the largest common factor that keeps every such triangle above that
//    (exact: a triangle's area is a quadratic in the factor). The margins stay
//    ordered under it, the neutral face being ordered too.
void deform(const FaceMesh& mesh, const AuBasis& basis, const AuIntensities& intensities, std::span<glm::vec3> out);
std::vector<glm::vec3> deform(const FaceMesh& mesh, const AuBasis& basis, const AuIntensities& intensities);

}  // namespace facsimile::face
