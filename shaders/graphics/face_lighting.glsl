// Lambert with an ambient floor: one light, the direction in the push block.
vec3 lit(vec3 albedo, vec3 normal, vec4 light) {
  const float diffuse = max(dot(normal, light.xyz), 0.0);
  return albedo * (light.w + (1.0 - light.w) * diffuse);
}
