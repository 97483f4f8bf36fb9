// The colour of each face::Part in the flat mode, and how much the textured mode keeps
// of the texture there. Evaluated per vertex and interpolated, so where two Parts meet
// the colour blends across one ring of triangles instead of following their jagged
// outline (a triangle has no Part of its own, only its vertices do).
vec3 partColour(uint code) {
  if (code == kPartUpperLip || code == kPartLowerLip) return vec3(0.72, 0.36, 0.36);
  if (code == kPartEyeball) return vec3(0.93, 0.93, 0.90);
  if (code == kPartMouthInterior) return vec3(0.22, 0.08, 0.08);
  if (code == kPartBrow) return vec3(0.62, 0.48, 0.40);
  return vec3(0.86, 0.70, 0.60);  // skin, lids, nose
}

// The mouth's interior is darkened: its uvs map onto the closed lips of a photo.
float textureShade(uint code) { return code == kPartMouthInterior ? 0.25 : 1.0; }
