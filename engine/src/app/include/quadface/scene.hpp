#pragma once
// The application layer's scene (issue 17): what the command line and `quadface serve` both work
// on, loaded once and asked by name. A head always comes with its neutral face *with* region
// weights (make_neutral_face(HeadAsset)), so FAP values and conformity do not depend on which
// front end asked; a name resolves the same way everywhere (the six by name or alias, FDTs of the
// library, Whissell words, Plutchik dyads).
#include "quadface/affect.hpp"
#include "quadface/fdt.hpp"
#include "quadface/fdt_to_fap.hpp"
#include "quadface/head.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace quadface {

/// The library's FDT of `name`, or of another name of the same one of the six (smile = joy,
/// sad = sadness, ...); "neutral" is always known (the identity unless the library has its own).
/// nullptr when absent.
const Fdt* find_expression_fdt(const FdtLibrary& library, std::string_view name);
/// Like find_expression_fdt; Error(Usage) listing the library's names when absent.
const Fdt& expression_fdt(const FdtLibrary& library, std::string_view name);

/// A name read as blend parts (C = N + Σ t_k (E_k − N)) and how it was read.
struct Resolved {
    std::vector<BlendPart> parts; ///< empty for neutral
    std::string how;              ///< "expression", "Whissell word of anger, t = ...", ...
};

/// Where the expression data lies; an empty path leaves that part empty.
struct ExpressionFiles {
    std::string fdt;      ///< an FDT file or a directory of them
    std::string whissell; ///< scenes/affect/whissell.json
    std::string plutchik; ///< scenes/affect/plutchik.json
};

/// The FDT library with the affect tables: the one name -> blend resolver.
class Expressions {
public:
    Expressions() = default;
    Expressions(FdtLibrary library, std::string library_path, WhissellTable whissell,
                PlutchikTable plutchik);
    /// Error(Input) naming the file for bad data.
    static Expressions load(const ExpressionFiles& files);

    const FdtLibrary& library() const { return library_; }
    /// The FDT file or folder the library came from ("" when none was given).
    const std::string& library_path() const { return library_path_; }
    const WhissellTable& whissell() const { return whissell_; }
    const PlutchikTable& plutchik() const { return plutchik_; }

    /// find_expression_fdt on the library.
    const Fdt* find(std::string_view name) const;
    /// Neutral, an FDT of the library, or one of the six by any of its names (whether or not the
    /// library has its FDT).
    bool is_expression(std::string_view name) const;
    /// `name` at intensity t: an expression (one part at t), a Whissell word (its family at
    /// t · a_I/a_E, paper eq. 7), or a Plutchik dyad (both expressions at t/2). Error(Usage)
    /// "unknown expression 'NAME': ..." listing what is known otherwise.
    Resolved resolve(std::string_view name, double t) const;
    /// Whether every part has an FDT.
    bool available(const std::vector<BlendPart>& parts) const;
    /// Error(Usage) "no FDT for expression 'E' (in PATH | no FDT library given)" for the first
    /// part without one.
    void require(const std::vector<BlendPart>& parts) const;
    /// C = N + Σ scale · t_k (E_k − N); every part must have an FDT (require()).
    Fdt blend(const std::vector<BlendPart>& parts, double scale = 1.0) const;

private:
    FdtLibrary library_;
    std::string library_path_;
    WhissellTable whissell_;
    PlutchikTable plutchik_;
};

/// A head ready for FAP and conformity work.
struct SceneHead {
    std::string name;
    HeadAsset asset;
    NeutralFace neutral; ///< make_neutral_face(asset): with each feature point's region weights
};

/// `asset` with its neutral face; `name` "" takes the asset's own name.
SceneHead make_scene_head(HeadAsset asset, std::string name = "");

/// Heads and expressions: the state both front ends keep.
struct Scene {
    std::vector<SceneHead> heads; ///< the first is the default
    Expressions expressions;

    /// By name; "" is the first head. Error(Usage) "unknown head 'X' (known: ...)".
    const SceneHead& head(std::string_view name = "") const;
    /// FAP values of an FDT on a head (the standard mapping).
    FapFrame faps(const SceneHead& head, const Fdt& fdt) const;
};

/// Loads heads from head directories (made by `quadface import`), naming two of one name
/// "name", "name-2", ...; Error(Input) naming the directory for bad assets.
std::vector<SceneHead> load_scene_heads(const std::vector<std::string>& dirs);

} // namespace quadface
