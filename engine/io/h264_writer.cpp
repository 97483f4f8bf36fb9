#include "io/h264_writer.h"

#include <opencv2/core.hpp>

#include "core/error.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace facsimile::io {

namespace {

std::string reason(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// 4:2:0 halves the chroma in both directions, so x264 takes even sizes only: an odd
// frame is padded by its last row or column.
int even(int n) { return n + (n & 1); }

}  // namespace

struct H264Writer::State {
  std::string path;
  cv::Size size, coded;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  SwsContext* convert = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  cv::Mat padded;
  int64_t next = 0;
  bool closed = false;

  ~State() {
    sws_freeContext(convert);
    av_frame_free(&frame);
    av_packet_free(&packet);
    avcodec_free_context(&codec);
    if (format && format->pb) avio_closep(&format->pb);
    avformat_free_context(format);
  }

  [[noreturn]] void fail(const std::string& what, int code) const {
    throw Error("'" + path + "': H.264 " + what + " failed (" + reason(code) + ")");
  }

  // Sends `input` (null: the end) and writes every packet the encoder has ready.
  void send(const AVFrame* input) {
    if (const int code = avcodec_send_frame(codec, input); code < 0) fail("encoding", code);
    for (;;) {
      const int code = avcodec_receive_packet(codec, packet);
      if (code == AVERROR(EAGAIN) || code == AVERROR_EOF) return;
      if (code < 0) fail("encoding", code);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      const int written = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (written < 0) fail("writing", written);
    }
  }
};

std::unique_ptr<H264Writer> H264Writer::open(const std::string& path, double fps, cv::Size size) {
  auto s = std::make_unique<State>();
  s->path = path;
  s->size = size;
  s->coded = {even(size.width), even(size.height)};
  const AVCodec* encoder = avcodec_find_encoder_by_name("libx264");
  if (!encoder || size.width < 2 || size.height < 2) return nullptr;
  if (avformat_alloc_output_context2(&s->format, nullptr, "mp4", path.c_str()) < 0 || !s->format) return nullptr;
  s->codec = avcodec_alloc_context3(encoder);
  s->stream = avformat_new_stream(s->format, nullptr);
  s->frame = av_frame_alloc();
  s->packet = av_packet_alloc();
  if (!s->codec || !s->stream || !s->frame || !s->packet) return nullptr;
  const AVRational rate = av_d2q(fps, 100000);
  s->codec->width = s->coded.width;
  s->codec->height = s->coded.height;
  s->codec->pix_fmt = AV_PIX_FMT_YUV420P;
  s->codec->time_base = av_inv_q(rate);
  s->codec->framerate = rate;
  // One thread: the pipeline's own work keeps the other core busy (x264 took one
  // thread per core and more before, and the flow waited for it).
  s->codec->thread_count = 1;
  if (s->format->oformat->flags & AVFMT_GLOBALHEADER) s->codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(s->codec->priv_data, "preset", "ultrafast", 0);
  av_opt_set(s->codec->priv_data, "crf", "23", 0);
  // x264's own report of each file (its CPU's features, the profile chosen) is no
  // user's business; its errors are.
  av_opt_set(s->codec->priv_data, "x264-params", "log=0", 0);  // X264_LOG_ERROR
  if (avcodec_open2(s->codec, encoder, nullptr) < 0) return nullptr;
  if (avcodec_parameters_from_context(s->stream->codecpar, s->codec) < 0) return nullptr;
  s->stream->time_base = s->codec->time_base;
  s->stream->avg_frame_rate = rate;
  if (avio_open(&s->format->pb, path.c_str(), AVIO_FLAG_WRITE) < 0) return nullptr;
  AVDictionary* options = nullptr;
  av_dict_set(&options, "movflags", "+faststart", 0);  // the index first, rewritten at the end
  const int header = avformat_write_header(s->format, &options);
  av_dict_free(&options);
  if (header < 0) return nullptr;
  s->frame->format = AV_PIX_FMT_YUV420P;
  s->frame->width = s->coded.width;
  s->frame->height = s->coded.height;
  if (av_frame_get_buffer(s->frame, 0) < 0) return nullptr;
  s->convert = sws_getContext(s->coded.width, s->coded.height, AV_PIX_FMT_BGR24, s->coded.width, s->coded.height,
                              AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!s->convert) return nullptr;
  return std::unique_ptr<H264Writer>(new H264Writer(std::move(s)));
}

H264Writer::H264Writer(std::unique_ptr<State> state) : state_(std::move(state)) {}

H264Writer::~H264Writer() {
  try {
    close();
  } catch (const Error&) {
    // Reported by close() to a caller who asks; a destructor has no one to tell.
  }
}

void H264Writer::write(const cv::Mat& frame) {
  State& s = *state_;
  if (s.closed) throw Error("'" + s.path + "': H.264 frame written after close()");
  if (frame.size() != s.size || frame.type() != CV_8UC3)
    throw Error("'" + s.path + "': a frame of another size or type than the video's");
  const cv::Mat* source = &frame;
  if (s.coded != s.size) {
    cv::copyMakeBorder(frame, s.padded, 0, s.coded.height - s.size.height, 0, s.coded.width - s.size.width,
                       cv::BORDER_REPLICATE);
    source = &s.padded;
  }
  if (const int code = av_frame_make_writable(s.frame); code < 0) s.fail("frame buffer", code);
  const uint8_t* planes[1] = {source->data};
  const int strides[1] = {static_cast<int>(source->step[0])};
  sws_scale(s.convert, planes, strides, 0, s.coded.height, s.frame->data, s.frame->linesize);
  s.frame->pts = s.next++;
  s.send(s.frame);
}

void H264Writer::close() {
  State& s = *state_;
  if (s.closed) return;
  s.closed = true;
  s.send(nullptr);
  if (const int code = av_write_trailer(s.format); code < 0) s.fail("index", code);
  if (s.format->pb->error < 0) s.fail("writing", s.format->pb->error);
  if (const int code = avio_closep(&s.format->pb); code < 0) s.fail("closing", code);
}

}  // namespace facsimile::io
