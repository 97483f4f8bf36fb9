// FACS Action Units on the 3D face (paper §3.2, DESIGN §4): a per-vertex basis at
// unit intensity, so that a face is neutral + Σ intensity·delta — what the vertex
// shader draws and what the glTF export writes as one morph target per AU target.
//
// Targets are named like OpenFace's columns, zero-padded ("AU01", "AU12"), with the
// subject's left and right one-sided variants where FACS scores one-sided action
// ("AU12_L", "AU12_R"; the wink exists only as "AU46_L"/"AU46_R"). Intensity runs
// 0..1 inside (1 = FACS's strongest, "E"); the OpenFace 0..5 scale converts by
// fromOpenFaceScale (r/5). Head movements AU51-56 are not deltas: a 30° turn is far
// outside what a linear morph can do (a linearised rotation grows the head by
// 1/cos), so deform() applies them as a true rotation about a neck pivot after the
// morphs, and the export carries them as a node rotation.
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

struct AuBasis {
  std::vector<AuTarget> targets;  // in code order, each bilateral target before its _L, _R
  // Index of a target; -1 if there is none.
  [[nodiscard]] int index(std::string_view name) const;
};

// The basis of a mesh carrying the generic face's rows (genericFace(), or a fit of
// it with the same vertices): each AU's key displacements (face/au_catalog.h)
// interpolated harmonically over the rest (face/harmonic_fill.h).
AuBasis buildAuBasis(const FaceMesh& mesh);
// The basis of genericFace(), built on first use (a few milliseconds).
const AuBasis& genericAuBasis();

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
void deform(const FaceMesh& mesh, const AuBasis& basis, const AuIntensities& intensities, std::span<glm::vec3> out);
std::vector<glm::vec3> deform(const FaceMesh& mesh, const AuBasis& basis, const AuIntensities& intensities);

}  // namespace facsimile::face
