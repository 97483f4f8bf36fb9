// The block an invocation of a block stage owns (flow_shared.h's StripLayout,
// flow/strip_layout.h): columns [x0, x0 + block) of rows [y0, yEnd). Invocations are
// numbered across the whole dispatch (its x, then its rows of groups, for dispatches
// wider than the device's group count) and take the blocks strip by strip. False for
// the invocations past the last block.
bool stripBlock(StripLayout s, int block, int height, out int x0, out int y0, out int yEnd) {
  const uint i = gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x;
  x0 = 0;
  y0 = 0;
  yEnd = 0;
  if (i >= uint(s.columns) * uint(s.strips)) return false;
  x0 = int(i % uint(s.columns)) * block;
  y0 = int(i / uint(s.columns)) * s.rows;
  yEnd = min(y0 + s.rows, height);
  return true;
}
