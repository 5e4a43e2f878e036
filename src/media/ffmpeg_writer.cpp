// The FFmpeg half of animated output, built as the module attitude-media.so
// and loaded by media/animation.cpp only when a shot writes a clip, so that
// no other command loads FFmpeg's libraries (over a hundred shared objects,
// the Vulkan loader among them through libavfilter's libplacebo).
//
// Map:
//   Ff*, ff_error          owning handles of FFmpeg objects; its error codes as text
//   Output                 the temporary file, the muxer and one encoded stream
//   DirectWriter           .mp4, .webm, .apng: each frame converted (libswscale) and encoded
//   GifWriter              .gif: frames spooled to an unlinked temporary file while
//                          palettegen sees them, then paletteuse and the GIF encoder
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/atomic_file.hpp"
#include "media/animation.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

namespace attitude::media {

namespace {

struct FormatFree {
    void operator()(AVFormatContext* f) const { avformat_free_context(f); }
};
struct CodecFree {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameFree {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketFree {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwsFree {
    void operator()(SwsContext* s) const { sws_freeContext(s); }
};
struct GraphFree {
    void operator()(AVFilterGraph* g) const { avfilter_graph_free(&g); }
};
struct FileClose {
    void operator()(std::FILE* f) const { std::fclose(f); }
};
using FfFormat = std::unique_ptr<AVFormatContext, FormatFree>;
using FfCodec = std::unique_ptr<AVCodecContext, CodecFree>;
using FfFrame = std::unique_ptr<AVFrame, FrameFree>;
using FfPacket = std::unique_ptr<AVPacket, PacketFree>;
using FfSws = std::unique_ptr<SwsContext, SwsFree>;
using FfGraph = std::unique_ptr<AVFilterGraph, GraphFree>;

std::string ff_error(int code) {
    char text[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, text, sizeof text);
    return text;
}

const char* muxer_name(AnimationKind k) {
    switch (k) {
        case AnimationKind::Mp4:
            return "mp4";
        case AnimationKind::WebM:
            return "webm";
        case AnimationKind::Gif:
            return "gif";
        case AnimationKind::Apng:
            return "apng";
    }
    return "";
}

const char* encoder_name(AnimationKind k) {
    switch (k) {
        case AnimationKind::Mp4:
            return "libx264";
        case AnimationKind::WebM:
            return "libvpx-vp9";
        case AnimationKind::Gif:
            return "gif";
        case AnimationKind::Apng:
            return "apng";
    }
    return "";
}

AVPixelFormat encoded_format(const AnimationSettings& s) {
    switch (s.kind) {
        case AnimationKind::Mp4:
            return AV_PIX_FMT_YUV420P;
        case AnimationKind::WebM:
            return s.transparent ? AV_PIX_FMT_YUVA420P : AV_PIX_FMT_YUV420P;
        case AnimationKind::Gif:
            return AV_PIX_FMT_PAL8;
        case AnimationKind::Apng:
            return s.transparent ? AV_PIX_FMT_RGBA : AV_PIX_FMT_RGB24;
    }
    return AV_PIX_FMT_NONE;
}

// A frame of `format` and size, its buffers allocated.
Result<FfFrame> new_frame(AVPixelFormat format, int width, int height) {
    FfFrame f(av_frame_alloc());
    if (!f) return error("out of memory");
    f->format = format, f->width = width, f->height = height;
    if (const int r = av_frame_get_buffer(f.get(), 0); r < 0) return error(ff_error(r));
    return f;
}

// The temporary file beside the path, the muxer writing into it and one
// stream with its encoder. Everything it says names the path.
class Output {
  public:
    ~Output() {
        if (format_ && format_->pb) avio_closep(&format_->pb);
        if (!temporary_.empty()) ::unlink(temporary_.c_str());
    }

    Result<bool> open(const std::string& path, const AnimationSettings& s, int width, int height) {
        path_ = path;
        if (auto ok = check_output_target(path); !ok) return ok;
        // Created new (never an existing file's bytes, never through a link),
        // then opened again by libavformat, which the .mp4 muxer needs: it
        // reads its own file back to move the index to the front.
        const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
        int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno == EEXIST) {  // left by an earlier process of this id
            ::unlink(temporary.c_str());
            fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        }
        if (fd < 0) return fail(std::strerror(errno));
        ::close(fd);
        temporary_ = temporary;

        AVFormatContext* f = nullptr;
        if (const int r =
                avformat_alloc_output_context2(&f, nullptr, muxer_name(s.kind), temporary.c_str());
            r < 0)
            return fail(ff_error(r));
        format_.reset(f);
        const AVCodec* codec = avcodec_find_encoder_by_name(encoder_name(s.kind));
        if (!codec)
            return fail(std::string("this FFmpeg has no ") + encoder_name(s.kind) +
                        " encoder (Debian's libavcodec59 has)");
        codec_.reset(avcodec_alloc_context3(codec));
        if (!codec_) return fail("out of memory");
        AVCodecContext* c = codec_.get();
        c->width = width, c->height = height;
        c->pix_fmt = encoded_format(s);
        c->framerate = av_d2q(s.fps, 100000);
        c->time_base = av_inv_q(c->framerate);
        c->sample_aspect_ratio = AVRational{1, 1};
        if (s.kind == AnimationKind::Mp4 || s.kind == AnimationKind::WebM) {
            // The frames are sRGB; players treat BT.709-tagged video the way
            // they treat sRGB images (the two share primaries, and their
            // display transfer is near enough), while the sRGB transfer tag
            // is ignored or mishandled by common players.
            c->color_primaries = AVCOL_PRI_BT709;
            c->color_trc = AVCOL_TRC_BT709;
            c->colorspace = AVCOL_SPC_BT709;
            c->color_range = AVCOL_RANGE_MPEG;
        }
        if (format_->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        AVDictionary* options = nullptr;
        switch (s.kind) {
            case AnimationKind::Mp4:
                // crf 14: at least 40 dB (PSNR in yuv420p) on a 320x180 line drawing
                // (crf 18 gave 38.9 on a P frame; tests/shot/test_animation.py); "fast"
                // keeps a 720p clip at shot's frame rate on two cores.
                av_dict_set(&options, "preset", "fast", 0);
                av_dict_set(&options, "crf", "14", 0);
                av_dict_set(&options, "profile", "high", 0);
                break;
            case AnimationKind::WebM:
                av_dict_set(&options, "crf", "24", 0);
                av_dict_set(&options, "b", "0", 0);  // constant quality, no bit-rate cap
                av_dict_set(&options, "deadline", "realtime", 0);
                av_dict_set(&options, "cpu-used", "8", 0);
                av_dict_set(&options, "row-mt", "1", 0);
                break;
            case AnimationKind::Apng:
                av_dict_set(&options, "pred", "paeth", 0);
                break;
            case AnimationKind::Gif:
                break;
        }
        const int opened = avcodec_open2(c, codec, &options);
        av_dict_free(&options);
        if (opened < 0) return fail(std::string(encoder_name(s.kind)) + ": " + ff_error(opened));

        stream_ = avformat_new_stream(format_.get(), nullptr);
        if (!stream_) return fail("out of memory");
        stream_->time_base = c->time_base;
        stream_->avg_frame_rate = c->framerate;
        if (const int r = avcodec_parameters_from_context(stream_->codecpar, c); r < 0)
            return fail(ff_error(r));
        if (!s.software.empty()) av_dict_set(&format_->metadata, "comment", s.software.c_str(), 0);

        if (const int r = avio_open(&format_->pb, temporary.c_str(), AVIO_FLAG_WRITE); r < 0)
            return fail(ff_error(r));
        AVDictionary* muxing = nullptr;
        if (s.kind == AnimationKind::Mp4) av_dict_set(&muxing, "movflags", "+faststart", 0);
        if (s.kind == AnimationKind::Apng) av_dict_set(&muxing, "plays", "0", 0);
        if (s.kind == AnimationKind::Gif) av_dict_set(&muxing, "loop", "0", 0);
        const int header = avformat_write_header(format_.get(), &muxing);
        av_dict_free(&muxing);
        if (header < 0) return fail(ff_error(header));
        packet_.reset(av_packet_alloc());
        if (!packet_) return fail("out of memory");
        return true;
    }

    // One frame (its pts the frame's index), or nullptr to drain the encoder.
    Result<bool> encode(AVFrame* frame) {
        if (frame) frame->pts = next_pts_++;
        if (const int r = avcodec_send_frame(codec_.get(), frame); r < 0) return fail(ff_error(r));
        for (;;) {
            const int r = avcodec_receive_packet(codec_.get(), packet_.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return true;
            if (r < 0) return fail(ff_error(r));
            // Every frame lasts one frame time, the last one too.
            if (packet_->duration == 0) packet_->duration = 1;
            av_packet_rescale_ts(packet_.get(), codec_->time_base, stream_->time_base);
            packet_->stream_index = stream_->index;
            if (const int w = av_interleaved_write_frame(format_.get(), packet_.get()); w < 0)
                return fail(ff_error(w));
        }
    }

    Result<bool> finish() {
        if (auto drained = encode(nullptr); !drained) return drained;
        if (const int r = av_write_trailer(format_.get()); r < 0) return fail(ff_error(r));
        if (const int r = avio_closep(&format_->pb); r < 0) return fail(ff_error(r));
        // What is at the path may have changed while the clip was encoded.
        if (auto ok = check_output_target(path_); !ok) return ok;
        if (std::rename(temporary_.c_str(), path_.c_str()) != 0) return fail(std::strerror(errno));
        temporary_.clear();
        return true;
    }

    Error fail(const std::string& why) const {
        return error(path_ + ": cannot write (" + why + ")");
    }

  private:
    std::string path_, temporary_;
    FfFormat format_;
    FfCodec codec_;
    AVStream* stream_ = nullptr;
    FfPacket packet_;
    std::int64_t next_pts_ = 0;
};

// sRGB RGBA rows into `frame` (any format libswscale converts to), BT.709
// coefficients for YUV, the source full range and the video limited range.
Result<FfSws> converter(int width, int height, AVPixelFormat to) {
    FfSws sws(sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, to,
                             SWS_BICUBIC | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
    if (!sws)
        return error("libswscale cannot convert RGBA to " + std::string(av_get_pix_fmt_name(to)));
    const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
    sws_setColorspaceDetails(sws.get(), bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    return sws;
}

Error wrong_size(const render::Image& frame, const AnimationSettings& s) {
    return error("a frame of " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                 " in a clip of " + std::to_string(s.width) + "x" + std::to_string(s.height));
}

class DirectWriter final : public AnimationWriter {
  public:
    Result<bool> start(const std::string& path, const AnimationSettings& s) {
        settings_ = s;
        // yuv420p halves the chroma: H.264 wants an even size.
        const bool even = s.kind == AnimationKind::Mp4;
        encoded_width_ = even ? (s.width + 1) / 2 * 2 : s.width;
        encoded_height_ = even ? (s.height + 1) / 2 * 2 : s.height;
        if (auto ok = output_.open(path, s, encoded_width_, encoded_height_); !ok) return ok;
        auto sws = converter(encoded_width_, encoded_height_, encoded_format(s));
        if (!sws) return output_.fail(sws.error().message);
        sws_ = std::move(sws).value();
        return true;
    }

    Result<bool> add(const render::Image& frame) override {
        if (failed_) return output_.fail("an earlier frame failed");
        if (frame.width != settings_.width || frame.height != settings_.height)
            return failed_ = true, output_.fail(wrong_size(frame, settings_).message);
        const render::Image* source = &frame;
        if (encoded_width_ != frame.width || encoded_height_ != frame.height) {
            padded_ = padded(frame);
            source = &padded_;
        }
        auto f = new_frame(encoded_format(settings_), encoded_width_, encoded_height_);
        if (!f) return failed_ = true, output_.fail(f.error().message);
        const std::uint8_t* rows[1] = {source->rgba.data()};
        const int stride[1] = {source->width * 4};
        sws_scale(sws_.get(), rows, stride, 0, source->height, (*f)->data, (*f)->linesize);
        auto encoded = output_.encode(f->get());
        if (!encoded) return failed_ = true, encoded;
        ++frames_;
        return true;
    }

    Result<bool> finish() override {
        if (failed_) return output_.fail("an earlier frame failed");
        failed_ = true;  // once
        return output_.finish();
    }

    int frames_added() const override { return frames_; }

  private:
    // The frame with its last column and row repeated up to the encoded size.
    render::Image padded(const render::Image& frame) const {
        render::Image out;
        out.width = encoded_width_, out.height = encoded_height_;
        out.rgba.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) *
                        4);
        for (int y = 0; y < out.height; ++y)
            for (int x = 0; x < out.width; ++x)
                std::memcpy(
                    out.pixel(x, y),
                    frame.pixel(std::min(x, frame.width - 1), std::min(y, frame.height - 1)), 4);
        return out;
    }

    AnimationSettings settings_;
    int encoded_width_ = 0, encoded_height_ = 0;
    Output output_;
    FfSws sws_;
    render::Image padded_;
    int frames_ = 0;
    bool failed_ = false;
};

// A filter graph of buffer sources, one named filter and a buffer sink.
struct Graph {
    FfGraph graph;
    std::vector<AVFilterContext*> sources;
    AVFilterContext* sink = nullptr;
};

// Sources of (format, width, height) each, into `filter` with `args`, out to the sink.
Result<Graph> filter_graph(const std::vector<std::array<int, 3>>& inputs, AVRational time_base,
                           const char* filter, const std::string& args) {
    Graph g;
    g.graph.reset(avfilter_graph_alloc());
    if (!g.graph) return error("out of memory");
    // One thread: the shot renders the next frame on the other core.
    g.graph->nb_threads = 1;
    AVFilterContext* middle = nullptr;
    int r = avfilter_graph_create_filter(&middle, avfilter_get_by_name(filter), filter,
                                         args.c_str(), nullptr, g.graph.get());
    if (r < 0) return error(std::string(filter) + ": " + ff_error(r));
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        const std::string source_args = "video_size=" + std::to_string(inputs[i][1]) + "x" +
                                        std::to_string(inputs[i][2]) +
                                        ":pix_fmt=" + std::to_string(inputs[i][0]) +
                                        ":time_base=" + std::to_string(time_base.num) + "/" +
                                        std::to_string(time_base.den) + ":pixel_aspect=1/1";
        AVFilterContext* source = nullptr;
        r = avfilter_graph_create_filter(&source, avfilter_get_by_name("buffer"),
                                         ("in" + std::to_string(i)).c_str(), source_args.c_str(),
                                         nullptr, g.graph.get());
        if (r < 0) return error("buffer: " + ff_error(r));
        if ((r = avfilter_link(source, 0, middle, static_cast<unsigned>(i))) < 0)
            return error(ff_error(r));
        g.sources.push_back(source);
    }
    r = avfilter_graph_create_filter(&g.sink, avfilter_get_by_name("buffersink"), "out", nullptr,
                                     nullptr, g.graph.get());
    if (r < 0) return error("buffersink: " + ff_error(r));
    if ((r = avfilter_link(middle, 0, g.sink, 0)) < 0) return error(ff_error(r));
    if ((r = avfilter_graph_config(g.graph.get(), nullptr)) < 0)
        return error(std::string(filter) + ": " + ff_error(r));
    return g;
}

// An RGBA frame holding the image's pixels (copied: the graph keeps frames).
Result<FfFrame> rgba_frame(const render::Image& image, std::int64_t pts) {
    auto f = new_frame(AV_PIX_FMT_RGBA, image.width, image.height);
    if (!f) return f;
    av_image_copy_plane((*f)->data[0], (*f)->linesize[0], image.rgba.data(), image.width * 4,
                        image.width * 4, image.height);
    (*f)->pts = pts;
    return f;
}

class GifWriter final : public AnimationWriter {
  public:
    Result<bool> start(const std::string& path, const AnimationSettings& s) {
        settings_ = s;
        if (auto ok = output_.open(path, s, s.width, s.height); !ok) return ok;
        spool_.reset(std::tmpfile());
        if (!spool_)
            return output_.fail(std::string("no temporary file for the frames (") +
                                std::strerror(errno) + ")");
        // The whole clip's colours in one palette; a clear entry only when
        // the image is transparent (else all 256 are colours).
        auto g = filter_graph({{AV_PIX_FMT_RGBA, s.width, s.height}}, time_base(), "palettegen",
                              std::string("stats_mode=full:max_colors=256:reserve_transparent=") +
                                  (s.transparent ? "1" : "0"));
        if (!g) return output_.fail(g.error().message);
        palettegen_ = std::move(g).value();
        return true;
    }

    Result<bool> add(const render::Image& frame) override {
        if (failed_) return output_.fail("an earlier frame failed");
        if (frame.width != settings_.width || frame.height != settings_.height)
            return failed_ = true, output_.fail(wrong_size(frame, settings_).message);
        if (std::fwrite(frame.rgba.data(), 1, frame.rgba.size(), spool_.get()) != frame.rgba.size())
            return failed_ = true,
                   output_.fail("the frames' temporary file: " + std::string(std::strerror(errno)));
        auto f = rgba_frame(frame, frames_);
        if (!f) return failed_ = true, output_.fail(f.error().message);
        // Pushed through at once: palettegen keeps its histogram, not the frame.
        if (const int r = av_buffersrc_add_frame_flags(palettegen_.sources[0], f->get(),
                                                       AV_BUFFERSRC_FLAG_PUSH);
            r < 0)
            return failed_ = true, output_.fail("palettegen: " + ff_error(r));
        ++frames_;
        return true;
    }

    Result<bool> finish() override {
        if (failed_) return output_.fail("an earlier frame failed");
        failed_ = true;  // once
        auto palette = take_palette();
        if (!palette) return output_.fail(palette.error().message);
        auto g = filter_graph({{AV_PIX_FMT_RGBA, settings_.width, settings_.height},
                               {(*palette)->format, (*palette)->width, (*palette)->height}},
                              time_base(), "paletteuse",
                              "dither=sierra2_4a:diff_mode=rectangle:alpha_threshold=128");
        if (!g) return output_.fail(g.error().message);
        (*palette)->pts = 0;
        if (const int r = av_buffersrc_add_frame(g->sources[1], palette->get()); r < 0)
            return output_.fail("paletteuse: " + ff_error(r));
        if (const int r = av_buffersrc_add_frame(g->sources[1], nullptr); r < 0)
            return output_.fail("paletteuse: " + ff_error(r));
        std::rewind(spool_.get());
        render::Image frame;
        frame.width = settings_.width, frame.height = settings_.height;
        frame.rgba.resize(static_cast<std::size_t>(frame.width) *
                          static_cast<std::size_t>(frame.height) * 4);
        for (int i = 0; i <= frames_; ++i) {
            if (i < frames_) {
                if (std::fread(frame.rgba.data(), 1, frame.rgba.size(), spool_.get()) !=
                    frame.rgba.size())
                    return output_.fail("the frames' temporary file could not be read back");
                auto f = rgba_frame(frame, i);
                if (!f) return output_.fail(f.error().message);
                if (const int r = av_buffersrc_add_frame(g->sources[0], f->get()); r < 0)
                    return output_.fail("paletteuse: " + ff_error(r));
            } else if (const int r = av_buffersrc_add_frame(g->sources[0], nullptr); r < 0) {
                return output_.fail("paletteuse: " + ff_error(r));
            }
            if (auto drained = drain(g.value()); !drained) return drained;
        }
        return output_.finish();
    }

    int frames_added() const override { return frames_; }

  private:
    AVRational time_base() const { return av_inv_q(av_d2q(settings_.fps, 100000)); }

    Result<FfFrame> take_palette() {
        if (const int r = av_buffersrc_add_frame(palettegen_.sources[0], nullptr); r < 0)
            return error("palettegen: " + ff_error(r));
        FfFrame palette(av_frame_alloc());
        if (!palette) return error("out of memory");
        if (const int r = av_buffersink_get_frame(palettegen_.sink, palette.get()); r < 0)
            return error("palettegen: " + ff_error(r));
        return palette;
    }

    // Every paletted frame the graph has ready, to the GIF encoder.
    Result<bool> drain(Graph& g) {
        for (;;) {
            FfFrame out(av_frame_alloc());
            if (!out) return output_.fail("out of memory");
            const int r = av_buffersink_get_frame(g.sink, out.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return true;
            if (r < 0) return output_.fail("paletteuse: " + ff_error(r));
            out->pict_type = AV_PICTURE_TYPE_NONE;
            if (auto encoded = output_.encode(out.get()); !encoded) return encoded;
        }
    }

    AnimationSettings settings_;
    Output output_;
    std::unique_ptr<std::FILE, FileClose> spool_;  // unlinked: gone with the process
    Graph palettegen_;
    int frames_ = 0;
    bool failed_ = false;
};

}  // namespace

}  // namespace attitude::media

// The module's entry point (media/animation.hpp: kMediaEntryPoint).
extern "C" __attribute__((visibility("default"))) void attitude_media_open_v1(
    const char* path, const attitude::media::AnimationSettings* settings,
    attitude::media::OpenedWriter* out) {
    using namespace attitude::media;
    av_log_set_level(AV_LOG_ERROR);  // the encoders' own chatter is not the user's business
    if (settings->kind == AnimationKind::Gif) {
        auto w = std::make_unique<GifWriter>();
        if (auto ok = w->start(path, *settings); !ok) {
            out->error = ok.error().message;
            return;
        }
        out->writer = std::move(w);
        return;
    }
    auto w = std::make_unique<DirectWriter>();
    if (auto ok = w->start(path, *settings); !ok) {
        out->error = ok.error().message;
        return;
    }
    out->writer = std::move(w);
}
