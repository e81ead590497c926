// Issue 19: ICT-FaceKit's 100 identity shapes as a compact PCA basis in the head asset.
#include "import.hpp"
#include "obj_reader.hpp"

#include "quadface/error.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <regex>

namespace quadface::import {

namespace fs = std::filesystem;

namespace {

// identityNNN.obj in index order (the archive's order is not sorted).
std::vector<fs::path> identity_files(const fs::path& root) {
    const fs::path dir = fs::exists(root / "FaceXModel") ? root / "FaceXModel" : root;
    std::vector<fs::path> files;
    const std::regex name("identity[0-9]{3}\\.obj");
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
            if (std::regex_match(e.path().filename().string(), name)) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.size() < 2)
        throw_input(dir.string() + ": expected FaceXModel/identityNNN.obj shapes, found " +
                    std::to_string(files.size()));
    return files;
}

} // namespace

void import_ict_identities(HeadAsset& head, const fs::path& archive, const fs::path& cache_dir,
                           std::size_t components) {
    std::string sha;
    if (!fs::is_regular_file(archive))
        throw_input(archive.string() + ": ICT-FaceKit identity archive not found");
    const fs::path root = extract_archive(archive, cache_dir, sha);
    const std::vector<fs::path> files = identity_files(root);
    const std::size_t n = head.mesh.vertex_count(), m = files.size(), dims = 3 * n;
    // Y: each person's offset from the neutral, one row per person.
    Eigen::MatrixXd y(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(dims));
    for (std::size_t i = 0; i < m; ++i) {
        const std::vector<glm::vec3> p = read_obj_positions(files[i]);
        if (p.size() != n)
            throw_input(files[i].string() + ": " + std::to_string(p.size()) +
                        " vertices, the head has " + std::to_string(n) + " (not its topology)");
        for (std::size_t v = 0; v < n; ++v)
            for (int c = 0; c < 3; ++c)
                y(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(3 * v + std::size_t(c))) =
                    double(p[v][c]) - double(head.mesh.positions[v][c]);
    }
    const Eigen::RowVectorXd mean = y.colwise().mean();
    y.rowwise() -= mean;
    // PCA through the m × m Gram matrix (m people ≪ 3n coordinates).
    const Eigen::MatrixXd gram = y * y.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
    const auto mi = static_cast<Eigen::Index>(m);
    const std::size_t k_count = std::min(components, m - 1);
    double total = 0.0, kept = 0.0;
    for (Eigen::Index j = 0; j < mi; ++j) total += std::max(0.0, eig.eigenvalues()(j));
    IdentityBasis b;
    b.components = k_count;
    b.mean.resize(dims);
    for (std::size_t d = 0; d < dims; ++d) b.mean[d] = static_cast<float>(mean(Eigen::Index(d)));
    b.basis.resize(k_count * dims);
    Eigen::MatrixXd coeff(mi, static_cast<Eigen::Index>(k_count));
    Eigen::MatrixXd comps(static_cast<Eigen::Index>(k_count), static_cast<Eigen::Index>(dims));
    const double dof = static_cast<double>(m - 1);
    for (std::size_t k = 0; k < k_count; ++k) {
        const Eigen::Index j = mi - 1 - static_cast<Eigen::Index>(k); // eigenvalues ascend
        const double lambda = eig.eigenvalues()(j);
        if (!(lambda > 0.0))
            throw_input(archive.string() + ": the identities span fewer than " +
                        std::to_string(k_count) + " directions");
        kept += lambda;
        const double sd = std::sqrt(lambda / dof);
        // u = Yᵀv / √λ (unit), component = sd · u, coefficient of person i = v_i · √(m − 1).
        const Eigen::RowVectorXd comp = (y.transpose() * eig.eigenvectors().col(j)).transpose() *
                                        (sd / std::sqrt(lambda));
        comps.row(static_cast<Eigen::Index>(k)) = comp;
        for (std::size_t d = 0; d < dims; ++d)
            b.basis[k * dims + d] = static_cast<float>(comp(Eigen::Index(d)));
        coeff.col(static_cast<Eigen::Index>(k)) = eig.eigenvectors().col(j) * std::sqrt(dof);
    }
    b.explained = total > 0.0 ? kept / total : 1.0;
    b.lo.assign(k_count, 0.0f);
    b.hi.assign(k_count, 0.0f);
    for (std::size_t i = 0; i < m; ++i) {
        std::vector<float> c(k_count);
        for (std::size_t k = 0; k < k_count; ++k) {
            c[k] = static_cast<float>(coeff(Eigen::Index(i), Eigen::Index(k)));
            b.lo[k] = std::min(b.lo[k], c[k]);
            b.hi[k] = std::max(b.hi[k], c[k]);
        }
        b.people.push_back(std::move(c));
    }
    // The worst vertex of any person rebuilt from its kept coefficients.
    const Eigen::MatrixXd residual = y - coeff * comps;
    for (Eigen::Index i = 0; i < mi; ++i)
        for (std::size_t v = 0; v < n; ++v)
            b.max_error = std::max(
                b.max_error, residual.row(i).segment(static_cast<Eigen::Index>(3 * v), 3).norm());
    head.identity = std::move(b);
    head.provenance["identities"] = archive.filename().string() + " (" + std::to_string(m) +
                                    " people, sha256 " + sha + ")";
    char line[160];
    std::snprintf(line, sizeof line, "PCA: %zu of %zu components, %.2f %% of the variance, worst "
                  "rebuilt vertex %.3f cm", k_count, m - 1, 100.0 * head.identity.explained,
                  head.identity.max_error);
    head.provenance["identity_basis"] = line;
}

} // namespace quadface::import
