#version 450
#extension GL_EXT_control_flow_attributes : require
// Edge-directed post-process antialiasing of the single-sampled frame (issue 16): FXAA-style
// (3.11 quality steps, whole-pixel search taps). CPU twin and the method: render/edge_aa.hpp,
// whose constants these literals are; keep the two in the same order of operations.
//   src  the frame as rendered, RGBA8 words (R in the low byte), copied out of the colour image
//        (rows of pc.pitch words)
//   dst  the filtered frame (the readback buffer, rows of pc.width words)
// In CLASSIFY one workgroup covers 16x8 invocations of one tile (gl_WorkGroupID.z is the tile),
// so the clamp of every neighbourhood to its tile, which keeps side-by-side heads from
// bleeding, is uniform. With QUADS (tile widths a multiple of 4) an invocation classifies 4
// pixels of a row from their 3x6 window, 3 vector + 6 scalar loads against 5 loads a pixel for
// the contrast test alone (per-lane loads are gathers on lavapipe; src4 / dst4 are the same
// buffers read and written 4 words at a time).
layout(local_size_x = 16, local_size_y = 8) in;
layout(constant_id = 0) const bool QUADS = false;
// The pass is three dispatches (render/aa_pass.cpp): CLASSIFY writes every pixel as drawn and
// lists the pixels with contrast; ARGS turns the list's length into the FILTER dispatch's size;
// FILTER runs the edge filter on the listed pixels only. On lavapipe a divergent branch saves
// nothing (both sides run under a lane mask, and a loop at least once), so filtering only
// where the contrast test passes has to be a dispatch of its own.
const uint CLASSIFY = 0u, ARGS = 1u, FILTER = 2u;
layout(constant_id = 1) const uint MODE = CLASSIFY;

layout(set = 0, binding = 0, r32ui) uniform readonly uimageBuffer src;
layout(set = 0, binding = 1, r32ui) uniform writeonly uimageBuffer dst;
layout(set = 0, binding = 2, rgba32ui) uniform readonly uimageBuffer src4;
layout(set = 0, binding = 3, rgba32ui) uniform writeonly uimageBuffer dst4;
// count: pixels listed; args: FILTER's dispatch size; list: their indices y * width + x
layout(set = 0, binding = 4) buffer Work { uint count; uint args[3]; uint list[]; } work;

layout(push_constant) uniform Push {
    uint width, height, tile_width, tile_height, pitch;
} pc;

const float THRESHOLD = 0.125;
const float THRESHOLD_MIN = 2037.0; // lumas in 1/65280 (edge_aa.hpp)
const float SUBPIXEL = 0.25;
const int STEPS = 10;
const int STEP[STEPS] = int[](1, 1, 1, 1, 1, 2, 2, 2, 4, 8);

ivec2 g_pos;
ivec2 g_lo;
ivec2 g_hi;

uint at(int dx, int dy) {
    ivec2 q = clamp(g_pos + ivec2(dx, dy), g_lo, g_hi);
    return imageLoad(src, q.y * int(pc.pitch) + q.x).x;
}

float luma(uint w) {
    uint sum = (w & 255u) * 77u + ((w >> 8) & 255u) * 150u + ((w >> 16) & 255u) * 29u;
    return float(sum);
}

float l(int dx, int dy) { return luma(at(dx, dy)); }

uint blend(uint m, uint s, float f) {
    uint o = 0u;
    for (int c = 0; c < 4; ++c) {
        float mb = float((m >> (8 * c)) & 255u);
        float sb = float((s >> (8 * c)) & 255u);
        o |= uint(mb + (sb - mb) * f + 0.5) << (8 * c);
    }
    return o;
}

// The 3x3 neighbourhood of one pixel: lumas n[row][column] (row = dy + 1, column = dx + 1) and
// the words of the pixel and its four neighbours, all clamped to the tile.
struct Hood {
    float n[3][3];
    uint m, north, south, west, east;
};

bool has_edge(Hood h) {
    float ln = h.n[0][1], lw = h.n[1][0], lm = h.n[1][1], le = h.n[1][2], ls = h.n[2][1];
    float lmax = max(max(max(ln, ls), max(lw, le)), lm);
    float lmin = min(min(min(ln, ls), min(lw, le)), lm);
    return !(lmax - lmin < max(THRESHOLD_MIN, lmax * THRESHOLD));
}

void list_pixel(uvec2 p) {
    work.list[atomicAdd(work.count, 1u)] = p.y * pc.width + p.x;
}

// The filter of one listed pixel: it reads nothing beyond the neighbourhood it is given but the
// taps of its edge search (a pixel without contrast starts with both ends found).
uint filter_hood(Hood h) {
    float lnw = h.n[0][0], ln = h.n[0][1], lne = h.n[0][2];
    float lw = h.n[1][0], lm = h.n[1][1], le = h.n[1][2];
    float lsw = h.n[2][0], ls = h.n[2][1], lse = h.n[2][2];
    float lmax = max(max(max(ln, ls), max(lw, le)), lm);
    float lmin = min(min(min(ln, ls), min(lw, le)), lm);
    float range = lmax - lmin;
    bool no_edge = range < max(THRESHOLD_MIN, lmax * THRESHOLD);
    float lns = ln + ls, lwe = lw + le;
    float lnwne = lnw + lne, lswse = lsw + lse, lnwsw = lnw + lsw, lnese = lne + lse;
    float edge_h = abs(-2.0 * lw + lnwsw) + 2.0 * abs(-2.0 * lm + lns) + abs(-2.0 * le + lnese);
    float edge_v = abs(-2.0 * ls + lswse) + 2.0 * abs(-2.0 * lm + lwe) + abs(-2.0 * ln + lnwne);
    bool horizontal = edge_h >= edge_v;

    float sub_a = ((lns + lwe) * 2.0 + (lnwsw + lnese)) * (1.0 / 12.0) - lm;
    float sub_c = clamp(abs(sub_a) / max(range, 1.0), 0.0, 1.0);
    float sub_f = (-2.0 * sub_c + 3.0) * (sub_c * sub_c);
    float subpixel = sub_f * sub_f * SUBPIXEL;

    float l1 = horizontal ? ln : lw, l2 = horizontal ? ls : le;
    float g1 = abs(l1 - lm), g2 = abs(l2 - lm);
    int side = g1 >= g2 ? -1 : 1;
    float l_side = side < 0 ? l1 : l2;
    float l_avg = 0.5 * (l_side + lm);
    float grad_scaled = 0.25 * max(g1, g2);
    ivec2 along = horizontal ? ivec2(1, 0) : ivec2(0, 1);
    ivec2 across = horizontal ? ivec2(0, side) : ivec2(side, 0);

    // The first taps, one pixel along the edge either way, lie in the neighbourhood.
    float tap_n = horizontal ? lw : ln, tap_p = horizontal ? le : ls;
    float tap_n_side = horizontal ? (side < 0 ? lnw : lsw) : (side < 0 ? lnw : lne);
    float tap_p_side = horizontal ? (side < 0 ? lne : lse) : (side < 0 ? lsw : lse);
    int dn = 1, dp = 1;
    float end_n = 0.5 * (tap_n + tap_n_side) - l_avg;
    float end_p = 0.5 * (tap_p + tap_p_side) - l_avg;
    bool done_n = no_edge || abs(end_n) >= grad_scaled, done_p = no_edge || abs(end_p) >= grad_scaled;
    for (int i = 1; i < STEPS && !(done_n && done_p); ++i) {
        if (!done_n) {
            dn += STEP[i];
            ivec2 t = -dn * along;
            end_n = 0.5 * (l(t.x, t.y) + l(t.x + across.x, t.y + across.y)) - l_avg;
            done_n = abs(end_n) >= grad_scaled;
        }
        if (!done_p) {
            dp += STEP[i];
            ivec2 t = dp * along;
            end_p = 0.5 * (l(t.x, t.y) + l(t.x + across.x, t.y + across.y)) - l_avg;
            done_p = abs(end_p) >= grad_scaled;
        }
    }
    bool centre_smaller = lm - l_avg < 0.0;
    bool nearer_n = dn < dp;
    bool good = nearer_n ? ((end_n < 0.0) != centre_smaller) : ((end_p < 0.0) != centre_smaller);
    float dist = float(min(dn, dp));
    float span = float(dn + dp);
    float edge_offset = good ? 0.5 - dist / span : 0.0;
    float f = max(edge_offset, subpixel);
    uint other = horizontal ? (side < 0 ? h.north : h.south) : (side < 0 ? h.west : h.east);
    return no_edge || !(f > 0.0) ? h.m : blend(h.m, other, f);
}

// The neighbourhood of the pixel at g_pos, 9 loads.
Hood hood_at() {
    Hood h;
    uint w[3][3];
    [[unroll]] for (int r = 0; r < 3; ++r)
        [[unroll]] for (int c = 0; c < 3; ++c) {
            w[r][c] = at(c - 1, r - 1);
            h.n[r][c] = luma(w[r][c]);
        }
    h.m = w[1][1];
    h.north = w[0][1];
    h.south = w[2][1];
    h.west = w[1][0];
    h.east = w[1][2];
    return h;
}

// CLASSIFY, four pixels x0 .. x0+3 of row y, all inside the tile: the 3x6 window is 3 vector
// and 6 scalar loads.
void classify_quad(uint x0, uint y) {
    uint w[3][6];
    float lw[3][6];
    [[unroll]] for (int r = 0; r < 3; ++r) {
        int row = clamp(int(y) + r - 1, g_lo.y, g_hi.y) * int(pc.pitch);
        uvec4 q = imageLoad(src4, (row + int(x0)) / 4);
        w[r][0] = imageLoad(src, row + max(int(x0) - 1, g_lo.x)).x;
        w[r][1] = q.x;
        w[r][2] = q.y;
        w[r][3] = q.z;
        w[r][4] = q.w;
        w[r][5] = imageLoad(src, row + min(int(x0) + 4, g_hi.x)).x;
        [[unroll]] for (int c = 0; c < 6; ++c)
            lw[r][c] = luma(w[r][c]);
    }
    imageStore(dst4, int((y * pc.width + x0) / 4u), uvec4(w[1][1], w[1][2], w[1][3], w[1][4]));
    [[unroll]] for (int i = 0; i < 4; ++i) {
        Hood h;
        [[unroll]] for (int r = 0; r < 3; ++r)
            [[unroll]] for (int c = 0; c < 3; ++c)
                h.n[r][c] = lw[r][i + c];
        if (has_edge(h))
            list_pixel(uvec2(x0 + uint(i), y));
    }
}

void main() {
    if (MODE == ARGS) {
        work.args[0] = (work.count + 127u) / 128u; // FILTER: 128 listed pixels a workgroup
        work.args[1] = 1u;
        work.args[2] = 1u;
        return;
    }
    if (MODE == FILTER) {
        uint i = gl_WorkGroupID.x * 128u + gl_LocalInvocationIndex;
        if (i >= work.count) return;
        uint index = work.list[i];
        uvec2 p = uvec2(index % pc.width, index / pc.width);
        uvec2 tile = uvec2(pc.tile_width, pc.tile_height);
        uvec2 lo = p - p % tile;
        g_lo = ivec2(lo);
        g_hi = ivec2(lo + tile - 1u);
        g_pos = ivec2(p);
        imageStore(dst, int(index), uvec4(filter_hood(hood_at())));
        return;
    }
    // CLASSIFY: one workgroup z per tile, so the clamp to the tile is uniform.
    uint columns = pc.width / pc.tile_width;
    uvec2 tile = uvec2(gl_WorkGroupID.z % columns, gl_WorkGroupID.z / columns);
    uvec2 lo = tile * uvec2(pc.tile_width, pc.tile_height);
    g_lo = ivec2(lo);
    g_hi = ivec2(lo + uvec2(pc.tile_width, pc.tile_height) - 1u);
    uvec2 p = lo + gl_WorkGroupID.xy * gl_WorkGroupSize.xy + gl_LocalInvocationID.xy;
    if (QUADS) {
        uint x0 = lo.x + (p.x - lo.x) * 4u;
        if (x0 > uint(g_hi.x) || p.y > uint(g_hi.y)) return;
        classify_quad(x0, p.y);
        return;
    }
    if (p.x > uint(g_hi.x) || p.y > uint(g_hi.y)) return;
    g_pos = ivec2(p);
    Hood h = hood_at();
    imageStore(dst, int(p.y * pc.width + p.x), uvec4(h.m));
    if (has_edge(h))
        list_pixel(p);
}
