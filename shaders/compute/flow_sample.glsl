// Bilinear sampling of a width×height texel buffer at (sx, sy) with replicate
// borders, every channel at once, each as flow::cpu's bilinear() does it.
vec4 bilinear(samplerBuffer values, int width, int height, float sxIn, float syIn) {
  const float sx = clamp(sxIn, 0.0, float(width - 1));
  const float sy = clamp(syIn, 0.0, float(height - 1));
  const int x0 = int(floor(sx));
  const int y0 = int(floor(sy));
  const int x1 = min(x0 + 1, width - 1);
  const int y1 = min(y0 + 1, height - 1);
  precise float fx = sx - float(x0);
  precise float fy = sy - float(y0);
  precise vec4 top = (1.0 - fx) * texelFetch(values, y0 * width + x0) + fx * texelFetch(values, y0 * width + x1);
  precise vec4 bottom = (1.0 - fx) * texelFetch(values, y1 * width + x0) + fx * texelFetch(values, y1 * width + x1);
  precise vec4 result = (1.0 - fy) * top + fy * bottom;
  return result;
}
