// The MPEG-4 FAP and FDP tables.
//
// Source: ../shared/reference/mpeg4.md, which rebuilt the ISO/IEC 14496-2 tables from public
// implementations because the standard itself was not available as text:
//   FAP names and order   Greta FAPType.java (isir/greta), visage FBAPs.h, Xface DeformableGeometry
//   FAPU, U/B, +motion,   vAcademia Cal3D/Mpeg4FDP.cpp (commented MPEG4FAPS table), Greta
//   group, feature point  tools/Editors/.../aulibrary/Face.java, Xface FapFile.cpp scaleFAPVect
//   ranges                Greta's AU-library editor (Face.java): a model's ranges, not the standard
//   FDP descriptions      mpeg4.md §2 (Greta Face.java, a CANDIDE-3 annotation list, and the
//                         standard as recalled; rows marked "m" there are unconfirmed)
// Directions are in the face frame (x = the face's own left, y = up, z = forward; mpeg4.md §0).
// Angles (AU), the pupil scale (29, 30) and the high-level FAPs (1, 2) have no translation
// direction and carry a zero vector.
#include "quadface/error.hpp"
#include "quadface/mpeg4.hpp"

#include <array>

namespace quadface {

namespace {

enum class Dir : unsigned char { None, Left, Right, Up, Down, Forward };

glm::dvec3 to_vector(Dir d) {
    switch (d) {
    case Dir::Left:
        return {1, 0, 0};
    case Dir::Right:
        return {-1, 0, 0};
    case Dir::Up:
        return {0, 1, 0};
    case Dir::Down:
        return {0, -1, 0};
    case Dir::Forward:
        return {0, 0, 1};
    case Dir::None:
        break;
    }
    return {0, 0, 0};
}

struct FapRow {
    int number;
    std::string_view name;
    FapUnit unit;
    bool bidirectional;
    int group;
    FdpId fdp; // {0,0} = none
    Dir dir;
    int range_min, range_max;
    std::string_view motion;
};

using U = FapUnit;
constexpr bool B = true;   // bidirectional
constexpr bool Un = false; // unidirectional (or not applicable for FAPs 1, 2)

// mpeg4.md §1, one row per FAP. Notes carried over from that table:
// - 19/20: Xface moves the top eyelids along (0,-1,0.5) to slide over the eyeball; the standard's
//   motion is "down", which is what a FAP value measures, so the direction here is (0,-1,0).
// - 23-28 and 48-50: the standard's FDP column says "na"; implementations (vAcademia, Greta) use
//   3.5/3.6 and 7.1, kept here because the rotations need a centre.
// - 45 thrust_tongue_tip is in MW and 37-40 are in ES: standard quirks every implementation keeps.
// - 47 tongue_roll acts on 6.3 and 6.4; the row names 6.3 (6.4 is its mirror).
// - 41, 42, 47 are unidirectional (vAcademia FD_U); Greta's editor still offers ±900 / ±300.
// - 29/30 (pupil dilation) have no editor range in Greta: 0..0 here, so no linear mapping.
constexpr std::array<FapRow, fap_count> fap_rows{{
    {1, "viseme", U::None, Un, 1, {}, Dir::None, 0, 0, "na"},
    {2, "expression", U::None, Un, 1, {}, Dir::None, 0, 0, "na"},
    {3, "open_jaw", U::MNS, Un, 2, {2, 1}, Dir::Down, 0, 1080, "down"},
    {4, "lower_t_midlip", U::MNS, B, 2, {2, 2}, Dir::Down, -600, 600, "down"},
    {5, "raise_b_midlip", U::MNS, B, 2, {2, 3}, Dir::Up, -1860, 1860, "up"},
    {6, "stretch_l_cornerlip", U::MW, B, 2, {2, 4}, Dir::Left, -600, 600, "left"},
    {7, "stretch_r_cornerlip", U::MW, B, 2, {2, 5}, Dir::Right, -600, 600, "right"},
    {8, "lower_t_lip_lm", U::MNS, B, 2, {2, 6}, Dir::Down, -600, 600, "down"},
    {9, "lower_t_lip_rm", U::MNS, B, 2, {2, 7}, Dir::Down, -600, 600, "down"},
    {10, "raise_b_lip_lm", U::MNS, B, 2, {2, 8}, Dir::Up, -1860, 1860, "up"},
    {11, "raise_b_lip_rm", U::MNS, B, 2, {2, 9}, Dir::Up, -1860, 1860, "up"},
    {12, "raise_l_cornerlip", U::MNS, B, 2, {2, 4}, Dir::Up, -600, 600, "up"},
    {13, "raise_r_cornerlip", U::MNS, B, 2, {2, 5}, Dir::Up, -600, 600, "up"},
    {14, "thrust_jaw", U::MNS, Un, 2, {2, 1}, Dir::Forward, 0, 600, "forward"},
    {15, "shift_jaw", U::MW, B, 2, {2, 1}, Dir::Right, -1080, 1080, "right"},
    {16, "push_b_lip", U::MNS, B, 2, {2, 3}, Dir::Forward, -1080, 1080, "forward"},
    {17, "push_t_lip", U::MNS, B, 2, {2, 2}, Dir::Forward, -1080, 1080, "forward"},
    {18, "depress_chin", U::MNS, B, 2, {2, 10}, Dir::Up, -420, 420, "up"},
    {19, "close_t_l_eyelid", U::IRISD, B, 3, {3, 1}, Dir::Down, -1080, 1080, "down"},
    {20, "close_t_r_eyelid", U::IRISD, B, 3, {3, 2}, Dir::Down, -1080, 1080, "down"},
    {21, "close_b_l_eyelid", U::IRISD, B, 3, {3, 3}, Dir::Up, -600, 600, "up"},
    {22, "close_b_r_eyelid", U::IRISD, B, 3, {3, 4}, Dir::Up, -600, 600, "up"},
    {23, "yaw_l_eyeball", U::AU, B, 3, {3, 5}, Dir::None, -153600, 153600, "left"},
    {24, "yaw_r_eyeball", U::AU, B, 3, {3, 6}, Dir::None, -153600, 153600, "left"},
    {25, "pitch_l_eyeball", U::AU, B, 3, {3, 5}, Dir::None, -115200, 115200, "down"},
    {26, "pitch_r_eyeball", U::AU, B, 3, {3, 6}, Dir::None, -115200, 115200, "down"},
    {27, "thrust_l_eyeball", U::ES, B, 3, {3, 5}, Dir::Forward, -600, 600, "forward"},
    {28, "thrust_r_eyeball", U::ES, B, 3, {3, 6}, Dir::Forward, -600, 600, "forward"},
    {29, "dilate_l_pupil", U::IRISD, B, 3, {3, 5}, Dir::None, 0, 0, "growing"},
    {30, "dilate_r_pupil", U::IRISD, B, 3, {3, 6}, Dir::None, 0, 0, "growing"},
    {31, "raise_l_i_eyebrow", U::ENS, B, 4, {4, 1}, Dir::Up, -900, 900, "up"},
    {32, "raise_r_i_eyebrow", U::ENS, B, 4, {4, 2}, Dir::Up, -900, 900, "up"},
    {33, "raise_l_m_eyebrow", U::ENS, B, 4, {4, 3}, Dir::Up, -900, 900, "up"},
    {34, "raise_r_m_eyebrow", U::ENS, B, 4, {4, 4}, Dir::Up, -900, 900, "up"},
    {35, "raise_l_o_eyebrow", U::ENS, B, 4, {4, 5}, Dir::Up, -900, 900, "up"},
    {36, "raise_r_o_eyebrow", U::ENS, B, 4, {4, 6}, Dir::Up, -900, 900, "up"},
    {37, "squeeze_l_eyebrow", U::ES, B, 4, {4, 1}, Dir::Right, -900, 900, "right"},
    {38, "squeeze_r_eyebrow", U::ES, B, 4, {4, 2}, Dir::Left, -900, 900, "left"},
    {39, "puff_l_cheek", U::ES, B, 5, {5, 1}, Dir::Left, -900, 900, "left"},
    {40, "puff_r_cheek", U::ES, B, 5, {5, 2}, Dir::Right, -900, 900, "right"},
    {41, "lift_l_cheek", U::ENS, Un, 5, {5, 3}, Dir::Up, -900, 900, "up"},
    {42, "lift_r_cheek", U::ENS, Un, 5, {5, 4}, Dir::Up, -900, 900, "up"},
    {43, "shift_tongue_tip", U::MW, B, 6, {6, 1}, Dir::Right, -1080, 1080, "right"},
    {44, "raise_tongue_tip", U::MNS, B, 6, {6, 1}, Dir::Up, -1080, 1080, "up"},
    {45, "thrust_tongue_tip", U::MW, B, 6, {6, 1}, Dir::Forward, -1080, 1080, "forward"},
    {46, "raise_tongue", U::MNS, B, 6, {6, 2}, Dir::Up, -1080, 1080, "up"},
    {47, "tongue_roll", U::AU, Un, 6, {6, 3}, Dir::None, -300, 300, "concave upward"},
    {48, "head_pitch", U::AU, B, 7, {7, 1}, Dir::None, -1860, 1860, "down"},
    {49, "head_yaw", U::AU, B, 7, {7, 1}, Dir::None, -1860, 1860, "left"},
    {50, "head_roll", U::AU, B, 7, {7, 1}, Dir::None, -1860, 1860, "right"},
    {51, "lower_t_midlip_o", U::MNS, B, 8, {8, 1}, Dir::Down, -600, 600, "down"},
    {52, "raise_b_midlip_o", U::MNS, B, 8, {8, 2}, Dir::Up, -1860, 1860, "up"},
    {53, "stretch_l_cornerlip_o", U::MW, B, 8, {8, 3}, Dir::Left, -600, 600, "left"},
    {54, "stretch_r_cornerlip_o", U::MW, B, 8, {8, 4}, Dir::Right, -600, 600, "right"},
    {55, "lower_t_lip_lm_o", U::MNS, B, 8, {8, 5}, Dir::Down, -600, 600, "down"},
    {56, "lower_t_lip_rm_o", U::MNS, B, 8, {8, 6}, Dir::Down, -600, 600, "down"},
    {57, "raise_b_lip_lm_o", U::MNS, B, 8, {8, 7}, Dir::Up, -1860, 1860, "up"},
    {58, "raise_b_lip_rm_o", U::MNS, B, 8, {8, 8}, Dir::Up, -1860, 1860, "up"},
    {59, "raise_l_cornerlip_o", U::MNS, B, 8, {8, 3}, Dir::Up, -600, 600, "up"},
    {60, "raise_r_cornerlip_o", U::MNS, B, 8, {8, 4}, Dir::Up, -600, 600, "up"},
    {61, "stretch_l_nose", U::ENS, B, 9, {9, 1}, Dir::Left, -540, 540, "left"},
    {62, "stretch_r_nose", U::ENS, B, 9, {9, 2}, Dir::Right, -540, 540, "right"},
    {63, "raise_nose", U::ENS, B, 9, {9, 3}, Dir::Up, -680, 680, "up"},
    {64, "bend_nose", U::ENS, B, 9, {9, 3}, Dir::Right, -900, 900, "right"},
    {65, "raise_l_ear", U::ENS, B, 10, {10, 1}, Dir::Up, -900, 900, "up"},
    {66, "raise_r_ear", U::ENS, B, 10, {10, 2}, Dir::Up, -900, 900, "up"},
    {67, "pull_l_ear", U::ENS, B, 10, {10, 3}, Dir::Left, -900, 900, "left"},
    {68, "pull_r_ear", U::ENS, B, 10, {10, 4}, Dir::Right, -900, 900, "right"},
}};

std::array<FapInfo, fap_count> build_fap_table() {
    std::array<FapInfo, fap_count> table{};
    for (std::size_t i = 0; i < fap_count; ++i) {
        const FapRow& row = fap_rows[i];
        table[i] = FapInfo{row.number,
                           row.name,
                           row.unit,
                           row.bidirectional,
                           row.group,
                           row.fdp.group == 0 ? std::nullopt : std::optional<FdpId>(row.fdp),
                           to_vector(row.dir),
                           row.range_min,
                           row.range_max,
                           row.motion};
    }
    return table;
}

// The 84 feature points (mpeg4.md §2; group sizes 14, 14, 6, 4, 4, 1, 10, 15, 10, 6 from the
// _MPEG4ELEMENTS_H header). Left/right is the face's own; mostly odd indices on the left,
// but not always (2.4, 2.6, 2.8 and 8.10 are on the left too).
constexpr std::array<FdpInfo, 84> fdp_rows{{
    {{2, 1}, "bottom of the chin"},
    {{2, 2}, "middle point of inner upper lip contour"},
    {{2, 3}, "middle point of inner lower lip contour"},
    {{2, 4}, "left corner of inner lip contour"},
    {{2, 5}, "right corner of inner lip contour"},
    {{2, 6}, "midpoint between 2.2 and 2.4 on the inner upper lip contour"},
    {{2, 7}, "midpoint between 2.2 and 2.5 on the inner upper lip contour"},
    {{2, 8}, "midpoint between 2.3 and 2.4 on the inner lower lip contour"},
    {{2, 9}, "midpoint between 2.3 and 2.5 on the inner lower lip contour"},
    {{2, 10}, "chin boss"},
    {{2, 11}, "chin left corner"},
    {{2, 12}, "chin right corner"},
    {{2, 13}, "left corner of jaw bone"},
    {{2, 14}, "right corner of jaw bone"},
    {{3, 1}, "centre of upper inner left eyelid"},
    {{3, 2}, "centre of upper inner right eyelid"},
    {{3, 3}, "centre of lower inner left eyelid"},
    {{3, 4}, "centre of lower inner right eyelid"},
    {{3, 5}, "centre of the pupil of the left eye"},
    {{3, 6}, "centre of the pupil of the right eye"},
    {{3, 7}, "outer corner of the left eye"},
    {{3, 8}, "inner corner of the right eye"},
    {{3, 9}, "centre of lower outer left eyelid"},
    {{3, 10}, "centre of lower outer right eyelid"},
    {{3, 11}, "inner corner of the left eye"},
    {{3, 12}, "outer corner of the right eye"},
    {{3, 13}, "centre of upper outer left eyelid"},
    {{3, 14}, "centre of upper outer right eyelid"},
    {{4, 1}, "inner end of the left eyebrow"},
    {{4, 2}, "inner end of the right eyebrow"},
    {{4, 3}, "uppermost point of the left eyebrow"},
    {{4, 4}, "uppermost point of the right eyebrow"},
    {{4, 5}, "outer end of the left eyebrow"},
    {{4, 6}, "outer end of the right eyebrow"},
    {{5, 1}, "centre of the left cheek"},
    {{5, 2}, "centre of the right cheek"},
    {{5, 3}, "left cheek bone"},
    {{5, 4}, "right cheek bone"},
    {{6, 1}, "tip of the tongue"},
    {{6, 2}, "centre of the tongue body"},
    {{6, 3}, "left border of the tongue"},
    {{6, 4}, "right border of the tongue"},
    {{7, 1}, "top of spine, centre of head rotation"},
    {{8, 1}, "middle point of outer upper lip contour"},
    {{8, 2}, "middle point of outer lower lip contour"},
    {{8, 3}, "left corner of outer lip contour"},
    {{8, 4}, "right corner of outer lip contour"},
    {{8, 5}, "midpoint between 8.3 and 8.1 on the outer upper lip contour"},
    {{8, 6}, "midpoint between 8.4 and 8.1 on the outer upper lip contour"},
    {{8, 7}, "midpoint between 8.3 and 8.2 on the outer lower lip contour"},
    {{8, 8}, "midpoint between 8.4 and 8.2 on the outer lower lip contour"},
    {{8, 9}, "right high point of Cupid's bow"},
    {{8, 10}, "left high point of Cupid's bow"},
    {{9, 1}, "left nostril border"},
    {{9, 2}, "right nostril border"},
    {{9, 3}, "nose tip"},
    {{9, 4}, "bottom right edge of nose"},
    {{9, 5}, "bottom left edge of nose"},
    {{9, 6}, "right upper edge of nose bone"},
    {{9, 7}, "left upper edge of nose bone"},
    {{9, 8}, "top of the upper teeth"},
    {{9, 9}, "bottom of the lower teeth"},
    {{9, 10}, "bottom of the upper teeth"},
    {{9, 11}, "top of the lower teeth"},
    {{9, 12}, "middle lower edge of nose bone"},
    {{9, 13}, "left lower edge of nose bone"},
    {{9, 14}, "right lower edge of nose bone"},
    {{9, 15}, "bottom middle edge of nose"},
    {{10, 1}, "top of left ear"},
    {{10, 2}, "top of right ear"},
    {{10, 3}, "back of left ear"},
    {{10, 4}, "back of right ear"},
    {{10, 5}, "bottom of left ear lobe"},
    {{10, 6}, "bottom of right ear lobe"},
    {{10, 7}, "lower contact point between left lobe and face"},
    {{10, 8}, "lower contact point between right lobe and face"},
    {{10, 9}, "upper contact point between left ear and face"},
    {{10, 10}, "upper contact point between right ear and face"},
    {{11, 1}, "middle border between hair and forehead"},
    {{11, 2}, "right border between hair and forehead"},
    {{11, 3}, "left border between hair and forehead"},
    {{11, 4}, "top of skull"},
    {{11, 5}, "hair thickness over 11.4"},
    {{11, 6}, "back of skull"},
}};

} // namespace

std::span<const FapInfo, fap_count> fap_table() {
    static const std::array<FapInfo, fap_count> table = build_fap_table();
    return table;
}

std::span<const FdpInfo> fdp_table() { return fdp_rows; }

} // namespace quadface
