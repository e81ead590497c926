#include "quadface/sequence.hpp"

#include "quadface/atomic_file.hpp"
#include "quadface/error.hpp"
#include "quadface/interrupt.hpp"

#include <chrono>
#include <memory>

namespace quadface {

SequenceReport write_sequence(const std::vector<long long>& frames, const SequenceOutput& output,
                              const std::function<ImageRGBA8(long long, std::size_t)>& render,
                              Progress* progress) {
    if (frames.empty()) {
        throw_usage("no frames to render");
    }
    if (!output.images && !output.video) {
        throw_usage("no output: neither an image sequence pattern nor a video");
    }
    SequenceReport report;
    if (output.images) {
        output.images->require_placeholder("the image pattern");
        const std::string first = output.images->resolve(frames.front());
        check_image_extension(first);
        check_output_path(first);
        report.files.reserve(frames.size());
    }
    if (output.video) {
        check_video_output(*output.video);
    }
    const auto start = std::chrono::steady_clock::now();
    std::optional<ImageWritePool> pool;
    if (output.images) {
        pool.emplace(output.encode_threads, 0, output.image_options);
    }
    std::unique_ptr<VideoWriter> video;
    try {
        for (std::size_t i = 0; i < frames.size(); ++i) {
            throw_if_interrupted();
            ImageRGBA8 image = render(frames[i], i);
            throw_if_interrupted();
            if (output.video) {
                if (!video) {
                    video = std::make_unique<VideoWriter>(*output.video, image.width,
                                                          image.height, output.video_options);
                }
                video->write_frame(image);
            }
            std::string name;
            if (pool) {
                name = output.images->resolve(frames[i]);
                report.files.push_back(name);
                pool->submit(name, std::move(image));
            }
            if (progress != nullptr) {
                progress->step(name);
            }
        }
        if (pool) {
            pool->finish();
        }
        throw_if_interrupted();
        if (video) {
            video->finish();
            report.video = output.video->string();
        }
    } catch (...) {
        // Images already renamed into place are complete and stay; the rest go.
        if (pool) {
            pool->cancel();
        }
        if (video) {
            video->abort();
        }
        throw;
    }
    if (progress != nullptr) {
        progress->done();
    }
    report.frames = frames.size();
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

} // namespace quadface
