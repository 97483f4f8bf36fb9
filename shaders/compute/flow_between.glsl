// The flow F → T from two flows out of one frame A, AF = A → F and AT = A → T
// (flow::cpu::flowBetween): at pixel x of F the point of A that lands there is
// a = x - AF(x) (to first order in AF's gradient), and F → T there is AT(a) - AF(a),
// both bilinear with replicate borders. Needs flow_sample.glsl.
vec2 betweenAt(samplerBuffer toFrom, samplerBuffer toTo, int width, int height, ivec2 xy) {
  const vec2 here = texelFetch(toFrom, xy.y * width + xy.x).xy;
  precise float sx = float(xy.x) - here.x;
  precise float sy = float(xy.y) - here.y;
  precise vec2 between = bilinear(toTo, width, height, sx, sy).xy - bilinear(toFrom, width, height, sx, sy).xy;
  return between;
}
