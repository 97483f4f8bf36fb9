// Coarse to fine (flow::cpu::upsample): the coarse level's flow at (x/2, y/2) plus the
// offset of a region of interest (0 for whole levels), bilinear, doubled.
// Needs flow_sample.glsl.
vec2 upsampledAt(samplerBuffer coarse, UpsamplePush q, ivec2 xy) {
  precise float sx = 0.5 * float(xy.x) + q.offsetX;
  precise float sy = 0.5 * float(xy.y) + q.offsetY;
  precise vec2 doubled = 2.0 * bilinear(coarse, q.srcWidth, q.srcHeight, sx, sy).xy;
  return doubled;
}
