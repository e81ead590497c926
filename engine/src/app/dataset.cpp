// Running a dataset: shards, restart and the merged manifest (docs/formats.md "Datasets").
#include "quadface/dataset.hpp"

#include "io/json_file.hpp"
#include "quadface/atomic_file.hpp"
#include "quadface/compose.hpp"
#include "quadface/error.hpp"
#include "quadface/image_io.hpp"
#include "quadface/interrupt.hpp"
#include "quadface/landmarks.hpp"

#include <algorithm>
#include <cerrno>
#include <map>
#include <tuple>
#include <cstring>
#include <fcntl.h>
#include <unistd.h>

namespace quadface {
namespace fs = std::filesystem;
namespace {

using nlohmann::json;

constexpr const char* folder_file = "dataset.json";

std::string folder_text(const DatasetSpec& spec) {
    const json folder{{"schema", "quadface.dataset.folder"},
                      {"version", 1},
                      {"count", spec.count},
                      {"digits", sample_digits(spec.count)},
                      {"spec", spec.canonical}};
    return folder.dump(2) + "\n";
}

/// Atomic write that names the errno (a full disk says so) and leaves no half file. A failed
/// write is a runtime failure (exit 1): the input was fine, the disk was not.
void write_output(const fs::path& path, std::string_view bytes) {
    write_atomically_via(path, [&](const fs::path& temp) {
        const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (fd < 0) {
            throw Error(ErrorKind::Output, path.string() + ": cannot create: " +
                                               std::strerror(errno));
        }
        std::size_t done = 0;
        while (done < bytes.size()) {
            const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                const int e = n < 0 ? errno : EIO;
                ::close(fd);
                throw Error(ErrorKind::Runtime, path.string() + ": " + std::strerror(e) +
                                                    " (the samples written before it are "
                                                    "complete; rerun to continue)");
            }
            done += static_cast<std::size_t>(n);
        }
        if (::close(fd) != 0) {
            throw Error(ErrorKind::Runtime, path.string() + ": " + std::strerror(errno));
        }
    });
}

fs::path image_path(const fs::path& dir, std::uint64_t k, std::size_t digits) {
    return dir / "images" / (sample_name(k, digits) + ".png");
}
fs::path label_path(const fs::path& dir, std::uint64_t k, std::size_t digits) {
    return dir / "labels" / (sample_name(k, digits) + ".json");
}

/// The label is written after the image, so a sample is complete when both exist.
bool complete(const fs::path& dir, std::uint64_t k, std::size_t digits) {
    std::error_code ec;
    return fs::is_regular_file(label_path(dir, k, digits), ec) &&
           fs::is_regular_file(image_path(dir, k, digits), ec);
}

/// Temporary files of a run that was killed mid-write (write_atomically_via's ".tmp-" siblings).
void remove_stale_temporaries(const fs::path& dir) {
    for (const char* sub : {"images", "labels"}) {
        std::error_code ec;
        for (fs::directory_iterator it(dir / sub, ec), end; !ec && it != end; it.increment(ec)) {
            if (it->path().filename().string().find(".tmp-") != std::string::npos) {
                fs::remove(it->path(), ec);
            }
        }
    }
}

std::string csv_number(double v) { return json(v).dump(); }

} // namespace

void check_dataset_run(const DatasetSpec& spec, const DatasetRun& run) {
    if (run.shard_count == 0 || run.shard_index >= run.shard_count) {
        throw_usage("shard " + std::to_string(run.shard_index) + "/" +
                    std::to_string(run.shard_count) + ": I must be below N (shards are 0 .. N-1)");
    }
    const std::uint64_t files = 2 * spec.count + 3;
    if (files > max_dataset_files && !run.force) {
        throw_usage(spec.at("count", "count: " + std::to_string(spec.count) + " samples make " +
                                         std::to_string(files) +
                                         " files, over 10^7 (pass --force to write them)"));
    }
    const fs::path folder = run.dir / folder_file;
    check_output_path(folder);
    std::error_code ec;
    if (fs::exists(folder, ec)) {
        if (read_text_file(folder) != folder_text(spec)) {
            throw Error(ErrorKind::Output,
                        run.dir.string() + ": holds another dataset (its dataset.json differs "
                                           "from " + spec.source + "); use another folder");
        }
    }
}

DatasetResult run_dataset(const DatasetSpec& spec, const DatasetRun& run,
                          const LabelContext& context, const RendererFor& renderer_for) {
    check_dataset_run(spec, run);
    const std::size_t digits = sample_digits(spec.count);
    LabelContext labels = context;
    labels.digits = digits;
    std::error_code ec;
    if (!fs::exists(run.dir / folder_file, ec)) {
        write_output(run.dir / folder_file, folder_text(spec));
    }
    remove_stale_temporaries(run.dir);

    DatasetResult result;
    std::vector<std::uint64_t> pending;
    for (std::uint64_t k = run.shard_index; k < spec.count; k += run.shard_count) {
        ++result.shard_samples;
        if (complete(run.dir, k, digits)) {
            ++result.skipped;
        } else {
            pending.push_back(k);
        }
    }
    const std::size_t n = context.head->asset.mesh.vertex_count();
    // Frames of up to run.batch samples that share size, look and light, gathered from a window
    // of the pending samples. In plain k order the example spec's frames changed size (two
    // lights, batches of 1-4) and ran at about 1 sample/s under load, grouped at 6.9; one sample
    // per frame of a fixed size runs at 7.4, so the cost was likely the frame images the
    // renderer remakes for each new frame size.
    std::vector<std::vector<DatasetSample>> frames;
    std::size_t next = 0;
    auto next_frame = [&]() -> std::vector<DatasetSample> {
        if (frames.empty()) {
            const std::size_t end =
                std::min(pending.size(), next + std::max<std::size_t>(64, 4 * run.batch));
            std::map<std::tuple<std::uint32_t, std::uint32_t, std::string, std::string>,
                     std::vector<DatasetSample>>
                groups;
            std::vector<std::vector<DatasetSample>*> order;
            for (; next < end; ++next) {
                DatasetSample s = draw_sample(spec, pending[next]);
                auto& group = groups[{s.width, s.height, s.look, s.light}];
                if (group.empty()) order.push_back(&group);
                group.push_back(std::move(s));
            }
            for (auto* group : order) {
                for (std::size_t i = 0; i < group->size(); i += run.batch) {
                    const auto last = std::min(group->size(), i + run.batch);
                    frames.emplace_back(group->begin() + static_cast<std::ptrdiff_t>(i),
                                        group->begin() + static_cast<std::ptrdiff_t>(last));
                }
            }
            std::reverse(frames.begin(), frames.end());
        }
        std::vector<DatasetSample> frame = std::move(frames.back());
        frames.pop_back();
        return frame;
    };
    while (next < pending.size() || !frames.empty()) {
        throw_if_interrupted();
        const std::vector<DatasetSample> batch = next_frame();
        Renderer& renderer = renderer_for(batch.front().look, batch.front().light);
        std::vector<HeadInstance> heads;
        heads.reserve(batch.size());
        for (const auto& s : batch) {
            heads.push_back(sample_instance(s, *context.expressions, context.head->asset.identity));
        }
        const std::uint32_t w = batch.front().width, h = batch.front().height;
        // Tiles in rows of at most 4096 pixels, so large sizes stay within the device's limits.
        const auto columns = static_cast<std::uint32_t>(
            std::clamp<std::size_t>(4096 / w, 1, batch.size()));
        const ImageRGBA8 frame = renderer.render(heads, {w, h, columns});
        const DeformedHeads deformed = renderer.deform(heads);
        for (std::size_t i = 0; i < batch.size(); ++i) {
            const auto& s = batch[i];
            const ImageRGBA8 tile = crop(frame, static_cast<int>(i % columns * w),
                                         static_cast<int>(i / columns * h), static_cast<int>(w),
                                         static_cast<int>(h));
            ImageWriteOptions png;
            png.png_compression = 6;
            write_output(image_path(run.dir, s.k, digits), encode_png(tile, png));
            const std::span<const float> positions(deformed.positions.data() + i * n * 4, n * 4);
            const json label = sample_label(labels, s, heads[i], renderer, positions);
            write_output(label_path(run.dir, s.k, digits), label.dump(1) + "\n");
            ++result.rendered;
        }
        if (run.progress) {
            run.progress(result.skipped + result.rendered, result.shard_samples);
        }
    }
    if (run.shard_count == 1) {
        merge_dataset(run.dir);
        result.merged = true;
    }
    return result;
}

DatasetFolder inspect_dataset(const fs::path& dir) {
    const fs::path folder = dir / folder_file;
    std::error_code ec;
    if (!fs::is_regular_file(folder, ec)) {
        throw_input(dir.string() + ": no dataset.json here (not a dataset folder)");
    }
    const json doc = read_json_file(folder.string());
    if (!doc.is_object() || doc.value("schema", "") != "quadface.dataset.folder" ||
        !doc.contains("count") || !doc.at("count").is_number_unsigned() ||
        !doc.contains("digits") || !doc.at("digits").is_number_unsigned()) {
        throw_input(folder.string() + ": not a quadface dataset folder file");
    }
    DatasetFolder out;
    out.count = doc.at("count").get<std::uint64_t>();
    out.digits = doc.at("digits").get<std::size_t>();
    for (std::uint64_t k = 0; k < out.count; ++k) {
        if (!complete(dir, k, out.digits)) out.missing.push_back(k);
    }
    return out;
}

void merge_dataset(const fs::path& dir) {
    const DatasetFolder folder = inspect_dataset(dir);
    const std::uint64_t count = folder.count;
    const std::size_t digits = folder.digits;
    if (!folder.missing.empty()) {
        throw_input(dir.string() + ": " + std::to_string(folder.missing.size()) + " of " +
                    std::to_string(count) + " samples are missing (first: " +
                    sample_name(folder.missing.front(), digits) +
                    "); run the shards that hold them, then merge");
    }
    std::string manifest, csv = "k,image";
    for (std::size_t i = 0; i < ibug_landmark_count; ++i) {
        const std::string n = std::to_string(i);
        csv += ",x" + n + ",y" + n + ",visible" + n;
    }
    csv += "\n";
    for (std::uint64_t k = 0; k < count; ++k) {
        const fs::path path = label_path(dir, k, digits);
        const json label = read_json_file(path.string());
        try {
            const std::string name = sample_name(k, digits);
            const json line{{"k", k},
                            {"image", label.at("image")},
                            {"label", "labels/" + name + ".json"},
                            {"expression", label.at("expression")},
                            {"t", label.at("t")},
                            {"pose", label.at("pose")},
                            {"width", label.at("width")},
                            {"height", label.at("height")},
                            {"light", label.at("light")},
                            {"look", label.at("look")},
                            {"identity", label.at("identity").at("index")}};
            manifest += line.dump() + "\n";
            std::map<std::string, const json*> fdps;
            for (const auto& f : label.at("fdps")) {
                fdps[f.at("id").get<std::string>()] = &f;
            }
            csv += std::to_string(k) + "," + label.at("image").get<std::string>();
            for (std::size_t i = 0; i < ibug_landmark_count; ++i) {
                const auto& fdp = ibug_landmark(i).fdp;
                const auto it = fdp ? fdps.find(fdp->to_string()) : fdps.end();
                if (it == fdps.end() || it->second->at("x").is_null()) {
                    csv += ",,,";
                    continue;
                }
                const json& f = *it->second;
                csv += "," + csv_number(f.at("x").get<double>()) + "," +
                       csv_number(f.at("y").get<double>()) + "," +
                       (f.at("visible").get<bool>() ? "1" : "0");
            }
            csv += "\n";
        } catch (const json::exception& e) {
            throw_input(path.string() + ": not a dataset label (" + e.what() + ")");
        }
    }
    write_output(dir / "manifest.jsonl", manifest);
    write_output(dir / "landmarks.csv", csv);
}

} // namespace quadface
