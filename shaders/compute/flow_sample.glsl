// Bilinear sampling with replicate borders, as flow::cpu's bilinear().
// `values` must be a buffer array of floats with `channels` interleaved channels.
#define FLOW_BILINEAR(values, width, height, channels, channel, sxIn, syIn, result)          \
  {                                                                                          \
    const float sx_ = clamp(sxIn, 0.0, float(width - 1));                                    \
    const float sy_ = clamp(syIn, 0.0, float(height - 1));                                   \
    const int x0_ = int(floor(sx_));                                                         \
    const int y0_ = int(floor(sy_));                                                         \
    const int x1_ = min(x0_ + 1, width - 1);                                                 \
    const int y1_ = min(y0_ + 1, height - 1);                                                \
    precise float fx_ = sx_ - float(x0_);                                                    \
    precise float fy_ = sy_ - float(y0_);                                                    \
    precise float top_ = (1.0 - fx_) * values[(y0_ * width + x0_) * channels + channel] +    \
                         fx_ * values[(y0_ * width + x1_) * channels + channel];             \
    precise float bottom_ = (1.0 - fx_) * values[(y1_ * width + x0_) * channels + channel] + \
                            fx_ * values[(y1_ * width + x1_) * channels + channel];          \
    result = (1.0 - fy_) * top_ + fy_ * bottom_;                                             \
  }
