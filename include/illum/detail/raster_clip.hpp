// Homogeneous-space polygon clipping (Sutherland-Hodgman) used by the rasterizer: near, far,
// w > epsilon, and the x/y guard band planes.
#pragma once

#include <cstddef>

namespace illum::detail {

/// A clip-space position in double precision (clipping never overflows float-range input).
struct clip_position {
    double x, y, z, w;
};

/// A clip plane a x + b y + c z + d w + offset >= 0 (the inside half-space), with at most one
/// of a, b, c non-zero (the rasterizer's planes: x, y or z against w, or w alone).
struct clip_plane {
    double a, b, c, d, offset;
    constexpr double distance(const clip_position& p) const noexcept {
        return a * p.x + b * p.y + c * p.z + d * p.w + offset;
    }
    /// Moves p onto the plane along the axis the plane bounds (x, y or z from w; w when the
    /// plane is in w alone).
    constexpr void snap(clip_position& p) const noexcept {
        if (a != 0)
            p.x = -(d * p.w + offset) / a;
        else if (b != 0)
            p.y = -(d * p.w + offset) / b;
        else if (c != 0)
            p.z = -(d * p.w + offset) / c;
        else if (d != 0)
            p.w = -offset / d;
    }
};

/// A vertex of the polygon being clipped: position and the varying carried along.
template <class V>
struct clip_polygon_vertex {
    clip_position position;
    V varying;
};

/// The most vertices a triangle can have after clipping against 7 planes (3 + 7), rounded up.
inline constexpr std::size_t max_clip_vertices = 12;

/// Sutherland-Hodgman against one plane: `in` (count `n`) to `out` (returned count).
/// Each new vertex is computed from the inside vertex towards the outside one,
/// P = P_in + t (P_out - P_in), t = d_in / (d_in - d_out), so an edge shared by two triangles
/// is cut at the same point whichever triangle clips it (no cracks). Varyings are
/// interpolated linearly in clip space, v = (1 - t) v_in + t v_out.
template <class V>
std::size_t clip_against(const clip_plane& plane, const clip_polygon_vertex<V>* in, std::size_t n,
                         clip_polygon_vertex<V>* out) noexcept {
    std::size_t m = 0;
    if (n == 0) return 0;
    for (std::size_t i = 0; i < n; ++i) {
        const clip_polygon_vertex<V>& current = in[i];
        const clip_polygon_vertex<V>& next = in[(i + 1) % n];
        const double d_current = plane.distance(current.position);
        const double d_next = plane.distance(next.position);
        const bool current_inside = d_current >= 0;
        const bool next_inside = d_next >= 0;
        if (current_inside) out[m++] = current;
        if (current_inside != next_inside) {
            const clip_polygon_vertex<V>& inside = current_inside ? current : next;
            const clip_polygon_vertex<V>& outside = current_inside ? next : current;
            const double d_in = current_inside ? d_current : d_next;
            const double d_out = current_inside ? d_next : d_current;
            const double t = d_in / (d_in - d_out); // d_in >= 0 > d_out: denominator > 0
            clip_polygon_vertex<V> cut;
            cut.position = {inside.position.x + t * (outside.position.x - inside.position.x),
                            inside.position.y + t * (outside.position.y - inside.position.y),
                            inside.position.z + t * (outside.position.z - inside.position.z),
                            inside.position.w + t * (outside.position.w - inside.position.w)};
            // the plane's own coordinate set on the plane: interpolated, it carries t's
            // rounding times the edge's extent (an edge from x = -1e30 to 1e30 cut at the guard
            // band x = 2^20 w came out at x = 0, and a triangle holding the whole viewport drew
            // half of it)
            plane.snap(cut.position);
            cut.varying = inside.varying * float(1 - t) + outside.varying * float(t);
            out[m++] = cut;
        }
    }
    return m < 3 ? 0 : m;
}

} // namespace illum::detail
