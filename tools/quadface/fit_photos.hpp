#pragma once
// quadface fit --photos: correspondences from neutral / expressive photo pairs (issue 21).
#include "cli.hpp"

#include "quadface/fdt.hpp"
#include "quadface/head.hpp"
#include "quadface/landmarks.hpp"

#include <string>
#include <vector>

namespace quadface::cli {

struct PhotoCorrespondences {
    CorrespondenceSet set;
    Provenance provenance; ///< image hashes, landmark counts, the pairs' alignment residuals
    std::vector<std::string> warnings;
};

/// `photos` alternate neutral, expressive (one or more pairs, all of one expression). Each
/// photo must show exactly one face; Error(Input) naming the photo otherwise. The pairs' points
/// are pooled, then made dense on `head`'s face vertices (dense_photo_correspondences), so the
/// least-squares fit averages them.
PhotoCorrespondences photo_correspondences(const std::vector<std::string>& photos,
                                           unsigned upsample, const HeadAsset& head);

} // namespace quadface::cli
