#include "picture.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace cdem::io {

namespace {

// Matplotlib's viridis (CC0), sampled at 256 points and rounded to 8 bits.
// clang-format off
constexpr std::uint32_t viridis_table[256] = {
    0x440154, 0x440256, 0x450457, 0x450559, 0x46075a, 0x46085c, 0x460a5d, 0x460b5e,
    0x470d60, 0x470e61, 0x471063, 0x471164, 0x471365, 0x481467, 0x481668, 0x481769,
    0x48186a, 0x481a6c, 0x481b6d, 0x481c6e, 0x481d6f, 0x481f70, 0x482071, 0x482173,
    0x482374, 0x482475, 0x482576, 0x482677, 0x482878, 0x482979, 0x472a7a, 0x472c7a,
    0x472d7b, 0x472e7c, 0x472f7d, 0x46307e, 0x46327e, 0x46337f, 0x463480, 0x453581,
    0x453781, 0x453882, 0x443983, 0x443a83, 0x443b84, 0x433d84, 0x433e85, 0x423f85,
    0x424086, 0x424186, 0x414287, 0x414487, 0x404588, 0x404688, 0x3f4788, 0x3f4889,
    0x3e4989, 0x3e4a89, 0x3e4c8a, 0x3d4d8a, 0x3d4e8a, 0x3c4f8a, 0x3c508b, 0x3b518b,
    0x3b528b, 0x3a538b, 0x3a548c, 0x39558c, 0x39568c, 0x38588c, 0x38598c, 0x375a8c,
    0x375b8d, 0x365c8d, 0x365d8d, 0x355e8d, 0x355f8d, 0x34608d, 0x34618d, 0x33628d,
    0x33638d, 0x32648e, 0x32658e, 0x31668e, 0x31678e, 0x31688e, 0x30698e, 0x306a8e,
    0x2f6b8e, 0x2f6c8e, 0x2e6d8e, 0x2e6e8e, 0x2e6f8e, 0x2d708e, 0x2d718e, 0x2c718e,
    0x2c728e, 0x2c738e, 0x2b748e, 0x2b758e, 0x2a768e, 0x2a778e, 0x2a788e, 0x29798e,
    0x297a8e, 0x297b8e, 0x287c8e, 0x287d8e, 0x277e8e, 0x277f8e, 0x27808e, 0x26818e,
    0x26828e, 0x26828e, 0x25838e, 0x25848e, 0x25858e, 0x24868e, 0x24878e, 0x23888e,
    0x23898e, 0x238a8d, 0x228b8d, 0x228c8d, 0x228d8d, 0x218e8d, 0x218f8d, 0x21908d,
    0x21918c, 0x20928c, 0x20928c, 0x20938c, 0x1f948c, 0x1f958b, 0x1f968b, 0x1f978b,
    0x1f988b, 0x1f998a, 0x1f9a8a, 0x1e9b8a, 0x1e9c89, 0x1e9d89, 0x1f9e89, 0x1f9f88,
    0x1fa088, 0x1fa188, 0x1fa187, 0x1fa287, 0x20a386, 0x20a486, 0x21a585, 0x21a685,
    0x22a785, 0x22a884, 0x23a983, 0x24aa83, 0x25ab82, 0x25ac82, 0x26ad81, 0x27ad81,
    0x28ae80, 0x29af7f, 0x2ab07f, 0x2cb17e, 0x2db27d, 0x2eb37c, 0x2fb47c, 0x31b57b,
    0x32b67a, 0x34b679, 0x35b779, 0x37b878, 0x38b977, 0x3aba76, 0x3bbb75, 0x3dbc74,
    0x3fbc73, 0x40bd72, 0x42be71, 0x44bf70, 0x46c06f, 0x48c16e, 0x4ac16d, 0x4cc26c,
    0x4ec36b, 0x50c46a, 0x52c569, 0x54c568, 0x56c667, 0x58c765, 0x5ac864, 0x5cc863,
    0x5ec962, 0x60ca60, 0x63cb5f, 0x65cb5e, 0x67cc5c, 0x69cd5b, 0x6ccd5a, 0x6ece58,
    0x70cf57, 0x73d056, 0x75d054, 0x77d153, 0x7ad151, 0x7cd250, 0x7fd34e, 0x81d34d,
    0x84d44b, 0x86d549, 0x89d548, 0x8bd646, 0x8ed645, 0x90d743, 0x93d741, 0x95d840,
    0x98d83e, 0x9bd93c, 0x9dd93b, 0xa0da39, 0xa2da37, 0xa5db36, 0xa8db34, 0xaadc32,
    0xaddc30, 0xb0dd2f, 0xb2dd2d, 0xb5de2b, 0xb8de29, 0xbade28, 0xbddf26, 0xc0df25,
    0xc2df23, 0xc5e021, 0xc8e020, 0xcae11f, 0xcde11d, 0xd0e11c, 0xd2e21b, 0xd5e21a,
    0xd8e219, 0xdae319, 0xdde318, 0xdfe318, 0xe2e418, 0xe5e419, 0xe7e419, 0xeae51a,
    0xece51b, 0xefe51c, 0xf1e51d, 0xf4e61e, 0xf6e620, 0xf8e621, 0xfbe723, 0xfde725,
};
// clang-format on

} // namespace

Rgb viridis(double t) {
    if (!(t > 0.0))
        t = 0.0;
    if (t > 1.0)
        t = 1.0;
    const auto k = static_cast<std::size_t>(std::lround(255.0 * t));
    const std::uint32_t c = viridis_table[k];
    return {static_cast<std::uint8_t>(c >> 16), static_cast<std::uint8_t>(c >> 8),
            static_cast<std::uint8_t>(c)};
}

double percentile(std::span<const double> values, double p) {
    std::vector<double> v;
    v.reserve(values.size());
    for (const double x : values)
        if (std::isfinite(x))
            v.push_back(x);
    if (v.empty())
        return std::numeric_limits<double>::quiet_NaN();
    p = std::clamp(p, 0.0, 100.0);
    const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
    const auto k = static_cast<std::size_t>(std::floor(pos));
    const double frac = pos - static_cast<double>(k);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    const double lo = v[k];
    if (k + 1 >= v.size() || frac == 0.0)
        return lo;
    const double hi = *std::min_element(v.begin() + static_cast<std::ptrdiff_t>(k + 1), v.end());
    return lo + frac * (hi - lo);
}

namespace {

// --- A 5 × 7 bitmap font ----------------------------------------------------------------------
// Rows 0–6 are the cap height (row 6 the baseline), rows 7–8 the descenders; '#' is ink. Missing
// rows are blank.
struct Glyph {
    char32_t code;
    std::array<const char*, 9> rows;
};

// clang-format off
constexpr Glyph font[] = {
    {U' ', {}},
    {U'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {U'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {U'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {U'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {U'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {U'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {U'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {U'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {U'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {U'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {U'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {U',', {".....", ".....", ".....", ".....", ".....", ".##..", ".##..", "..#..", ".#..."}},
    {U'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {U'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {U'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {U'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {U')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {U'[', {".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."}},
    {U']', {".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."}},
    {U'<', {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."}},
    {U'>', {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."}},
    {U'/', {"....#", "....#", "...#.", "..#..", ".#...", "#....", "#...."}},
    {U':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {U'%', {"##..#", "##..#", "...#.", "..#..", ".#...", "#..##", "#..##"}},
    {U'^', {"..#..", ".#.#.", "#...#", ".....", ".....", ".....", "....."}},
    {U'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
    {U'|', {"..#..", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {U'\'', {"..#..", "..#..", ".#..."}},
    {U'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
    {U'!', {"..#..", "..#..", "..#..", "..#..", "..#..", ".....", "..#.."}},
    {U'_', {".....", ".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {U'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {U'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {U'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {U'D', {"####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."}},
    {U'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {U'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {U'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {U'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {U'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {U'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {U'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {U'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {U'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {U'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {U'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {U'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {U'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {U'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {U'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {U'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {U'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {U'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {U'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {U'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {U'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {U'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {U'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {U'b', {"#....", "#....", "####.", "#...#", "#...#", "#...#", "####."}},
    {U'c', {".....", ".....", ".###.", "#....", "#....", "#....", ".###."}},
    {U'd', {"....#", "....#", ".####", "#...#", "#...#", "#...#", ".####"}},
    {U'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {U'f', {"..##.", ".#...", "###..", ".#...", ".#...", ".#...", ".#..."}},
    {U'g', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {U'h', {"#....", "#....", "####.", "#...#", "#...#", "#...#", "#...#"}},
    {U'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {U'j', {"...#.", ".....", "..##.", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {U'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
    {U'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {U'm', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#.#.#", "#.#.#"}},
    {U'n', {".....", ".....", "####.", "#...#", "#...#", "#...#", "#...#"}},
    {U'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {U'p', {".....", ".....", "####.", "#...#", "#...#", "#...#", "####.", "#....", "#...."}},
    {U'q', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", "....#"}},
    {U'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {U's', {".....", ".....", ".####", "#....", ".###.", "....#", "####."}},
    {U't', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {U'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {U'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {U'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {U'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {U'y', {".....", ".....", "#...#", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {U'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
    {U'σ', {".....", ".....", ".####", "#..#.", "#...#", "#...#", ".###."}},
    {U'μ', {".....", ".....", "#...#", "#...#", "#...#", "#..##", "###.#", "#....", "#...."}},
    {U'⟨', {"...#.", "..#..", "..#..", ".#...", "..#..", "..#..", "...#."}},
    {U'⟩', {".#...", "..#..", "..#..", "...#.", "..#..", "..#..", ".#..."}},
};
// clang-format on

const Glyph& glyph(char32_t c) {
    for (const Glyph& g : font)
        if (g.code == c)
            return g;
    for (const Glyph& g : font)
        if (g.code == U'?')
            return g;
    return font[0];
}

// UTF-8 to code points; an invalid byte becomes U+FFFD (drawn as '?').
std::u32string decode_utf8(std::string_view s) {
    std::u32string out;
    for (std::size_t k = 0; k < s.size();) {
        const auto b = static_cast<unsigned char>(s[k]);
        int extra = 0;
        char32_t c = 0;
        if (b < 0x80)
            c = b;
        else if ((b & 0xe0) == 0xc0)
            c = b & 0x1f, extra = 1;
        else if ((b & 0xf0) == 0xe0)
            c = b & 0x0f, extra = 2;
        else if ((b & 0xf8) == 0xf0)
            c = b & 0x07, extra = 3;
        else {
            out.push_back(U'\uFFFD');
            ++k;
            continue;
        }
        bool ok = k + static_cast<std::size_t>(extra) < s.size();
        for (int e = 1; ok && e <= extra; ++e) {
            const auto t = static_cast<unsigned char>(s[k + static_cast<std::size_t>(e)]);
            if ((t & 0xc0) != 0x80)
                ok = false;
            else
                c = (c << 6) | (t & 0x3f);
        }
        if (!ok) {
            out.push_back(U'\uFFFD');
            ++k;
            continue;
        }
        out.push_back(c);
        k += 1 + static_cast<std::size_t>(extra);
    }
    return out;
}

constexpr int glyph_advance = 6; // font pixels per character
constexpr int line_rows = 11;    // font pixels per line (9 rows + leading)

// --- The canvas -------------------------------------------------------------------------------

struct ClipRect {
    int x0, y0, x1, y1; // [x0, x1) × [y0, y1)
};

class Canvas {
  public:
    Canvas(int w, int h, Rgb background) : image(w, h, background) {}
    RgbImage image;

    // Blends colour c over pixel (x, y) with coverage a in (0, 1].
    void blend(int x, int y, Rgb c, double a) {
        std::uint8_t* p = image.rgb.data() +
                          3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) +
                               static_cast<std::size_t>(x));
        if (a >= 1.0) {
            p[0] = c.r, p[1] = c.g, p[2] = c.b;
            return;
        }
        auto mix = [a](std::uint8_t from, std::uint8_t to) {
            return static_cast<std::uint8_t>(static_cast<int>(
                static_cast<double>(from) + a * (static_cast<double>(to) - from) + 0.5));
        };
        p[0] = mix(p[0], c.r), p[1] = mix(p[1], c.g), p[2] = mix(p[2], c.b);
    }

    void fill_rect(int x0, int y0, int x1, int y1, Rgb c) {
        x0 = std::max(x0, 0), y0 = std::max(y0, 0);
        x1 = std::min(x1, image.width), y1 = std::min(y1, image.height);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x)
                blend(x, y, c, 1.0);
    }

    // A disk of radius r about (cx, cy) (continuous pixel coordinates), coverage
    // clamp(r − d + ½, 0, 1) with d the distance of the pixel centre.
    void fill_disk(double cx, double cy, double r, Rgb c, const ClipRect& clip) {
        const double reach = r + 0.5;
        const double inner = r > 0.5 ? (r - 0.5) * (r - 0.5) : -1.0;
        int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        if (!bounds(cx, cy, reach, reach, clip, x0, y0, x1, y1))
            return;
        for (int y = y0; y < y1; ++y) {
            const double dy = y + 0.5 - cy;
            for (int x = x0; x < x1; ++x) {
                const double dx = x + 0.5 - cx;
                const double d2 = dx * dx + dy * dy;
                if (d2 >= reach * reach)
                    continue;
                if (d2 <= inner)
                    blend(x, y, c, 1.0);
                else
                    blend(x, y, c, std::min(1.0, reach - std::sqrt(d2)));
            }
        }
    }

    // A circle of radius r drawn with a line of half width hw.
    void ring(double cx, double cy, double r, double hw, Rgb c, const ClipRect& clip) {
        const double reach = r + hw + 0.5;
        int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        if (!bounds(cx, cy, reach, reach, clip, x0, y0, x1, y1))
            return;
        const double in = std::max(0.0, r - hw - 0.5);
        for (int y = y0; y < y1; ++y) {
            const double dy = y + 0.5 - cy;
            for (int x = x0; x < x1; ++x) {
                const double dx = x + 0.5 - cx;
                const double d2 = dx * dx + dy * dy;
                if (d2 >= reach * reach || d2 <= in * in)
                    continue;
                const double a = hw + 0.5 - std::abs(std::sqrt(d2) - r);
                if (a > 0.0)
                    blend(x, y, c, std::min(1.0, a));
            }
        }
    }

    // A segment with round caps of half width hw.
    void segment(double ax, double ay, double bx, double by, double hw, Rgb c,
                 const ClipRect& clip) {
        const double reach = hw + 0.5;
        int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
        const double cx = 0.5 * (ax + bx), cy = 0.5 * (ay + by);
        if (!bounds(cx, cy, 0.5 * std::abs(bx - ax) + reach, 0.5 * std::abs(by - ay) + reach, clip,
                    x0, y0, x1, y1))
            return;
        const double ux = bx - ax, uy = by - ay;
        const double len2 = ux * ux + uy * uy;
        for (int y = y0; y < y1; ++y) {
            const double py = y + 0.5 - ay;
            for (int x = x0; x < x1; ++x) {
                const double px = x + 0.5 - ax;
                double t = len2 > 0.0 ? (px * ux + py * uy) / len2 : 0.0;
                t = std::clamp(t, 0.0, 1.0);
                const double ex = px - t * ux, ey = py - t * uy;
                const double d2 = ex * ex + ey * ey;
                if (d2 >= reach * reach)
                    continue;
                const double a = reach - std::sqrt(d2);
                blend(x, y, c, std::min(1.0, a));
            }
        }
    }

    // Text with its top-left corner at (x, y), each font pixel u × u; '_' lowers the next
    // character by 3 font rows (a subscript). Returns the width drawn.
    int text(int x, int y, std::string_view s, int u, Rgb c) {
        int pen = x;
        bool sub = false;
        for (const char32_t ch : decode_utf8(s)) {
            if (ch == U'_' && !sub) {
                sub = true;
                continue;
            }
            const Glyph& g = glyph(ch);
            const int top = y + (sub ? 3 * u : 0);
            for (int row = 0; row < 9; ++row) {
                const char* bits = g.rows[static_cast<std::size_t>(row)];
                if (bits == nullptr)
                    continue;
                for (int col = 0; col < 5 && bits[col] != '\0'; ++col)
                    if (bits[col] == '#')
                        fill_rect(pen + col * u, top + row * u, pen + (col + 1) * u,
                                  top + (row + 1) * u, c);
            }
            pen += glyph_advance * u;
            sub = false;
        }
        return pen - x;
    }

  private:
    bool bounds(double cx, double cy, double rx, double ry, const ClipRect& clip, int& x0, int& y0,
                int& x1, int& y1) const {
        const double fx0 = std::floor(cx - rx), fx1 = std::ceil(cx + rx);
        const double fy0 = std::floor(cy - ry), fy1 = std::ceil(cy + ry);
        if (!(fx1 > clip.x0 && fx0 < clip.x1 && fy1 > clip.y0 && fy0 < clip.y1))
            return false;
        x0 = static_cast<int>(std::max<double>(clip.x0, fx0));
        x1 = static_cast<int>(std::min<double>(clip.x1, fx1));
        y0 = static_cast<int>(std::max<double>(clip.y0, fy0));
        y1 = static_cast<int>(std::min<double>(clip.y1, fy1));
        return x0 < x1 && y0 < y1;
    }
};

// Width in pixels of a text drawn with Canvas::text.
int text_width(std::string_view s, int u) {
    int n = 0;
    bool sub = false;
    for (const char32_t ch : decode_utf8(s)) {
        if (ch == U'_' && !sub) {
            sub = true;
            continue;
        }
        ++n;
        sub = false;
    }
    return n > 0 ? (n * glyph_advance - 1) * u : 0;
}

// --- Numbers ----------------------------------------------------------------------------------

std::string format_fixed(double v, int decimals) {
    char buf[64];
    if (v == 0.0)
        v = 0.0; // no "-0"
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    return std::string(buf, r.ptr);
}

std::string format_general(double v, int digits) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
    return std::string(buf, r.ptr);
}

struct Ticks {
    std::vector<double> values; // display units
    std::vector<std::string> labels;
};

// 1, 2 or 5 × 10^k steps, about five ticks over [lo, hi].
Ticks nice_ticks(double lo, double hi) {
    Ticks t;
    const double span = hi - lo;
    if (!(span > 0.0) || !std::isfinite(span))
        return t;
    const double raw = span / 5.0;
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    double step = 10.0 * mag;
    for (const double m : {1.0, 2.0, 5.0})
        if (raw <= m * mag * (1.0 + 1e-9)) {
            step = m * mag;
            break;
        }
    const bool scientific = step < 1e-4 || std::max(std::abs(lo), std::abs(hi)) >= 1e6;
    const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    const auto k0 = static_cast<long long>(std::ceil(lo / step - 1e-9));
    const auto k1 = static_cast<long long>(std::floor(hi / step + 1e-9));
    for (long long k = k0; k <= k1; ++k) {
        const double v = static_cast<double>(k) * step;
        t.values.push_back(v);
        t.labels.push_back(scientific ? format_general(v, 3) : format_fixed(v, decimals));
    }
    return t;
}

// "Pa" with the SI prefix that brings the largest magnitude to [1, 1000).
void display_unit(const std::string& unit, double magnitude, double& factor, std::string& shown) {
    factor = 1.0;
    shown = unit;
    if (unit != "Pa")
        return;
    if (magnitude >= 1e9)
        factor = 1e-9, shown = "GPa";
    else if (magnitude >= 1e6)
        factor = 1e-6, shown = "MPa";
    else if (magnitude >= 1e3)
        factor = 1e-3, shown = "kPa";
}

void check_size(std::size_t n, std::size_t expected, bool may_be_empty, const char* what,
                const char* per) {
    if (n == expected || (may_be_empty && n == 0))
        return;
    throw std::invalid_argument("crack picture: " + std::string(what) + " has " +
                                std::to_string(n) + " entries for " + std::to_string(expected) +
                                " " + per + (may_be_empty ? " (or give none)" : ""));
}

} // namespace

CrackPictureImage render_crack_picture(const CrackPicture& pic) {
    const std::size_t n = pic.x.size();
    check_size(pic.y.size(), n, false, "y", "disks");
    check_size(pic.radius.size(), n, false, "radius", "disks");
    check_size(pic.field.size(), n, false, "field", "disks");
    check_size(pic.phase.size(), n, true, "phase", "disks");
    check_size(pic.failed.size(), n, true, "failed", "disks");
    const std::size_t nb = pic.bond_i.size();
    check_size(pic.bond_j.size(), nb, false, "bond_j", "bonds");
    check_size(pic.bond_family.size(), nb, false, "bond_family", "bonds");
    check_size(pic.bond_state.size(), nb, false, "bond_state", "bonds");
    for (std::size_t k = 0; k < nb; ++k)
        if (pic.bond_i[k] < 0 || pic.bond_j[k] < 0 ||
            static_cast<std::size_t>(pic.bond_i[k]) >= n ||
            static_cast<std::size_t>(pic.bond_j[k]) >= n)
            throw std::invalid_argument("crack picture: bond " + std::to_string(k) + " joins " +
                                        std::to_string(pic.bond_i[k]) + " and " +
                                        std::to_string(pic.bond_j[k]) + ", but there are " +
                                        std::to_string(n) + " disks");
    check_size(pic.path_y.size(), pic.path_x.size(), false, "path_y", "path_x points");
    const Box& box = pic.box;
    if (!(box.width() > 0.0) || !(box.height() > 0.0) || !std::isfinite(box.width()) ||
        !std::isfinite(box.height()))
        throw std::invalid_argument("crack picture: the box must have a positive finite width "
                                    "and height");
    if (!(pic.clip_percentile >= 0.0 && pic.clip_percentile <= 100.0))
        throw std::invalid_argument("crack picture: clip_percentile " +
                                    format_general(pic.clip_percentile, 6) + " is not in [0, 100]");
    if (pic.field_max && !std::isfinite(*pic.field_max))
        throw std::invalid_argument("crack picture: field_max is not finite");
    if (pic.width < 200)
        throw std::invalid_argument("crack picture: width " + std::to_string(pic.width) +
                                    " px is below the minimum of 200");
    const CrackPictureStyle& st = pic.style;
    auto is_fibre = [&](std::size_t k) {
        return !pic.phase.empty() && pic.phase[k] == Phase::fibre;
    };
    auto is_failed = [&](std::size_t k) { return !pic.failed.empty() && pic.failed[k] != 0; };

    // The colour scale: the mapped disks are the matrix disks that have not failed.
    std::vector<double> mapped;
    mapped.reserve(n);
    double peak = -std::numeric_limits<double>::infinity();
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k)
        if (!is_fibre(k) && !is_failed(k) && std::isfinite(pic.field[k])) {
            mapped.push_back(pic.field[k]);
            peak = std::max(peak, pic.field[k]);
            lowest = std::min(lowest, pic.field[k]);
        }
    double lo = 0.0, hi = 1.0;
    if (!mapped.empty()) {
        lo = lowest >= 0.0 ? 0.0 : percentile(mapped, 100.0 - pic.clip_percentile);
        hi = pic.field_max ? *pic.field_max : percentile(mapped, pic.clip_percentile);
    } else {
        peak = 0.0;
        if (pic.field_max)
            hi = *pic.field_max;
    }
    if (!(hi > lo))
        hi = lo + (lo != 0.0 ? std::abs(lo) : 1.0);
    const bool clipped = peak > hi;

    double factor = 1.0;
    std::string unit;
    display_unit(pic.field_unit, std::max(std::abs(lo), std::abs(hi)), factor, unit);
    const Ticks ticks = nice_ticks(lo * factor, hi * factor);
    std::string label = pic.field_label;
    if (!unit.empty())
        label += (label.empty() ? "[" : " [") + unit + "]";
    const std::string peak_label = "max " + format_general(peak * factor, 3);

    bool any_fibre = !pic.fibres.empty();
    for (std::size_t k = 0; k < n && !any_fibre; ++k)
        any_fibre = is_fibre(k);
    struct LegendEntry {
        int kind; // 0 line, 1 disk
        Rgb colour;
        std::string text;
    };
    std::vector<LegendEntry> legend = {{0, st.crack, "crack"}};
    if (any_fibre)
        legend.push_back({0, st.debond, "debond"});
    legend.push_back({1, st.failed_disk, "failed"});
    if (any_fibre)
        legend.push_back({1, st.fibre_disk, "fibre"});
    if (pic.path_x.size() > 1)
        legend.push_back({0, st.crack_path, "main crack"});
    if (!pic.tools.empty())
        legend.push_back({1, st.tool, "tool"});

    // Layout [px]: margin, specimen, margin, panel (colour bar, ticks, legend), margin.
    const int u = std::max(1, pic.width / 800); // font pixel
    const int m = 6 * u;
    const int line = line_rows * u;
    const int bar_w = 12 * u, tick_len = 3 * u, tick_gap = 2 * u;
    const int tri_h = clipped ? 8 * u : 0;
    int tick_text_w = 0;
    for (const auto& s : ticks.labels)
        tick_text_w = std::max(tick_text_w, text_width(s, u));
    const int swatch_w = 10 * u;
    int legend_w = 0;
    for (const auto& e : legend)
        legend_w = std::max(legend_w, swatch_w + 3 * u + text_width(e.text, u));
    const int panel_w = std::max({text_width(label, u), bar_w + tick_len + tick_gap + tick_text_w,
                                  bar_w + tick_gap + text_width(peak_label, u), legend_w}) +
                        2 * m;
    const int spec_w = pic.width - 2 * m - panel_w;
    if (spec_w < 50)
        throw std::invalid_argument("crack picture: width " + std::to_string(pic.width) +
                                    " px leaves no room for the specimen beside the colour bar");
    const double scale = spec_w / box.width();
    const auto spec_h = static_cast<int>(std::ceil(box.height() * scale));
    const int legend_h = static_cast<int>(legend.size()) * line;
    const int panel_min_h = m + line + m + tri_h + 60 * u + m + legend_h + m;
    const long long height_ll = std::max<long long>(spec_h + 2LL * m, panel_min_h);
    if (height_ll * pic.width > 100'000'000LL)
        throw std::invalid_argument("crack picture: " + std::to_string(pic.width) + " x " +
                                    std::to_string(height_ll) +
                                    " px is above 100 megapixels (box aspect " +
                                    format_general(box.height() / box.width(), 4) + ")");
    const int height = static_cast<int>(height_ll);

    CrackPictureImage out;
    out.scale = scale;
    out.origin_x = m;
    out.origin_y = m;
    out.box_xmin = box.xmin;
    out.box_ymax = box.ymax;
    out.field_min = lo;
    out.field_max = hi;
    out.field_peak = peak;

    Canvas cv(pic.width, height, st.background);
    const ClipRect spec_clip{0, 0, 2 * m + spec_w, height};
    auto px = [&](double x) { return out.origin_x + (x - box.xmin) * scale; };
    auto py = [&](double y) { return out.origin_y + (box.ymax - y) * scale; };

    // the box
    {
        const double hw = 0.5 * u;
        const double x0 = px(box.xmin), x1 = px(box.xmax), y0 = py(box.ymax), y1 = py(box.ymin);
        cv.segment(x0, y0, x1, y0, hw, st.box_outline, spec_clip);
        cv.segment(x1, y0, x1, y1, hw, st.box_outline, spec_clip);
        cv.segment(x1, y1, x0, y1, hw, st.box_outline, spec_clip);
        cv.segment(x0, y1, x0, y0, hw, st.box_outline, spec_clip);
    }
    // disks
    double radius_sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        radius_sum += pic.radius[k];
        Rgb c;
        if (is_failed(k))
            c = st.failed_disk;
        else if (is_fibre(k))
            c = st.fibre_disk;
        else if (!std::isfinite(pic.field[k]))
            c = st.no_data;
        else
            c = viridis((pic.field[k] - lo) / (hi - lo));
        cv.fill_disk(px(pic.x[k]), py(pic.y[k]), pic.radius[k] * scale, c, spec_clip);
    }
    // fibre circles and holes
    const double outline_hw = 0.5 * u;
    for (const Circle& f : pic.fibres)
        cv.ring(px(f.x), py(f.y), f.radius * scale, outline_hw, st.fibre_outline, spec_clip);
    for (const Circle& h : pic.holes)
        cv.ring(px(h.x), py(h.y), h.radius * scale, outline_hw, st.hole_outline, spec_clip);
    for (const Circle& t : pic.tools) {
        cv.fill_disk(px(t.x), py(t.y), t.radius * scale, st.tool, spec_clip);
        cv.ring(px(t.x), py(t.y), t.radius * scale, outline_hw, st.tool_outline, spec_clip);
    }
    // broken bonds: cracks first, debonding on top
    const double mean_r_px = n > 0 ? radius_sum / static_cast<double>(n) * scale : 0.0;
    const double crack_w = std::max(1.5 * u, 0.6 * mean_r_px);
    out.crack_width = crack_w;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t k = 0; k < nb; ++k) {
            if (pic.bond_state[k] != BondState::broken)
                continue;
            const bool interface = pic.bond_family[k] == BondFamily::interface;
            if (interface != (pass == 1))
                continue;
            const auto i = static_cast<std::size_t>(pic.bond_i[k]);
            const auto j = static_cast<std::size_t>(pic.bond_j[k]);
            cv.segment(px(pic.x[i]), py(pic.y[i]), px(pic.x[j]), py(pic.y[j]), 0.5 * crack_w,
                       interface ? st.debond : st.crack, spec_clip);
        }

    // the main crack's path over the broken bonds, thinner than them
    for (std::size_t k = 1; k < pic.path_x.size(); ++k)
        cv.segment(px(pic.path_x[k - 1]), py(pic.path_y[k - 1]), px(pic.path_x[k]),
                   py(pic.path_y[k]), 0.25 * crack_w, st.crack_path, spec_clip);

    // the panel
    const int panel_x = 2 * m + spec_w; // its left edge; contents start one margin in
    const int left = panel_x + m;
    int y = m;
    cv.text(left, y, label, u, st.text);
    y += line + m;
    const int bar_top = y + tri_h;
    const int bar_bottom = std::max(bar_top + 60 * u, height - m - legend_h - m);
    // the bar, top = hi, bottom = lo, one colour per pixel row
    for (int row = bar_top; row < bar_bottom; ++row) {
        const double t = 1.0 - (row + 0.5 - bar_top) / (bar_bottom - bar_top);
        cv.fill_rect(left, row, left + bar_w, row + 1, viridis(t));
    }
    if (clipped) { // matplotlib's extend = "max": a triangle of the top colour
        const Rgb top = viridis(1.0);
        for (int row = 0; row < tri_h; ++row) {
            const double half = 0.5 * bar_w * (row + 0.5) / tri_h;
            const double c = left + 0.5 * bar_w;
            for (int x = left; x < left + bar_w; ++x) {
                const double a = std::min(1.0, half + 0.5 - std::abs(x + 0.5 - c));
                if (a > 0.0)
                    cv.blend(x, y + row, top, a);
            }
        }
        cv.text(left + bar_w + tick_gap, y, peak_label, u, st.text);
    }
    const Rgb frame = st.text;
    const int fw = std::max(1, u / 2); // frame and tick thickness
    cv.fill_rect(left - fw, bar_top - fw, left + bar_w + fw, bar_top, frame);
    cv.fill_rect(left - fw, bar_bottom, left + bar_w + fw, bar_bottom + fw, frame);
    cv.fill_rect(left - fw, bar_top, left, bar_bottom, frame);
    cv.fill_rect(left + bar_w, bar_top, left + bar_w + fw, bar_bottom, frame);
    const double dlo = lo * factor, dhi = hi * factor;
    for (std::size_t k = 0; k < ticks.values.size(); ++k) {
        const double t = (ticks.values[k] - dlo) / (dhi - dlo);
        const int ty = static_cast<int>(std::lround(bar_bottom - t * (bar_bottom - bar_top)));
        const int ty0 = std::clamp(ty - u / 2, bar_top - fw, bar_bottom);
        cv.fill_rect(left + bar_w, ty0, left + bar_w + tick_len, ty0 + u, frame);
        cv.text(left + bar_w + tick_len + tick_gap, ty - (7 * u) / 2, ticks.labels[k], u, st.text);
    }
    // legend
    y = bar_bottom + m + u;
    const ClipRect all{0, 0, pic.width, height};
    for (const auto& e : legend) {
        const double cy = y + 3.5 * u;
        if (e.kind == 0)
            cv.segment(left + u, cy, left + swatch_w - u, cy, 0.5 * std::max(1.5 * u, 3.0 * u),
                       e.colour, all);
        else
            cv.fill_disk(left + 0.5 * swatch_w, cy, 3.5 * u, e.colour, all);
        cv.text(left + swatch_w + 3 * u, y, e.text, u, st.text);
        y += line;
    }

    out.image = std::move(cv.image);
    return out;
}

void write_crack_picture(const std::filesystem::path& path, const CrackPicture& picture) {
    write_png(path, render_crack_picture(picture).image);
}

CrackPicture crack_picture_of(const Particles& p, const Bonds& b, std::span<const double> field,
                              const Box& box) {
    CrackPicture pic;
    pic.x = p.x;
    pic.y = p.y;
    pic.radius = p.radius;
    pic.phase = p.phase;
    pic.field = field;
    pic.bond_i = b.i;
    pic.bond_j = b.j;
    pic.bond_family = b.family;
    pic.bond_state = b.state;
    pic.box = box;
    return pic;
}

} // namespace cdem::io
