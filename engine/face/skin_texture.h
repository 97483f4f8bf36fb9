// The generic face's built-in texture, made by code so that everything works with no
// photo (issue 4): skin with fine detail at several scales (which the optical flow
// of DESIGN §1 needs to see motion on a rendered face), brows, lids with the lash
// line, the eyes' whites and irises, red lips, the mouth's dark opening and the
// nostrils — each placed from the mesh's own feature points, so it follows any mesh
// that carries the 39 fitting points.
#pragma once

#include "core/image_rgba.h"
#include "face/face_mesh.h"

namespace facsimile::face {

// A size×size texture in `mesh`'s uv space (the neutral face's frontal projection,
// v down). Deterministic: the same mesh and size give the same bytes on every run
// and machine (integer hashing, no library random numbers). Error if the mesh lacks
// a fitting point, or size is outside 16..8192.
ImageRGBA generateSkinTexture(const FaceMesh& mesh, int size = 1024);

}  // namespace facsimile::face
