// The warp's sample (flow::cpu::warp): src at x + U(x), bilinear, replicate borders.
// Needs flow_sample.glsl.
float warpedAt(samplerBuffer src, int width, int height, ivec2 xy, vec2 u) {
  precise float sx = float(xy.x) + u.x;
  precise float sy = float(xy.y) + u.y;
  return bilinear(src, width, height, sx, sy).x;
}
