#include "gk/sim/depth_stats.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "gk/sim/rgbd_camera.hpp"

namespace gk {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kClusterPixels = 20;  // reference.md: "clusters of >= 20 px"
constexpr int kSide = 4;            // pixels in each flat run beside a step, and crossing it
constexpr int kSearch = 12;         // pixels searched for a flat run's valid pixels

double median(std::vector<double> x) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
  std::nth_element(x.begin(), mid, x.end());
  return *mid;
}

// Least-squares plane in inverse depth, 1/z = a x + b y + c with (x, y) the normalised
// image coordinates: exact for a plane seen by a pinhole. Fitted to the pixels of `z`
// (metres) flagged in `use`; returns false if singular.
struct Plane {
  double a = 0.0, b = 0.0, c = 0.0;
  double at(double x, double y) const { return 1.0 / (a * x + b * y + c); }
};

bool fitPlane(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
              const std::vector<char>& use, Plane& p) {
  // Normal equations about the centroid, for conditioning.
  double n = 0, sx = 0, sy = 0, sw = 0;
  for (std::size_t i = 0; i < zs.size(); ++i) {
    if (!use[i]) continue;
    n += 1;
    sx += xs[i];
    sy += ys[i];
    sw += 1.0 / zs[i];
  }
  if (n < 3) return false;
  const double mx = sx / n, my = sy / n, mw = sw / n;
  double xx = 0, xy = 0, yy = 0, xw = 0, yw = 0;
  for (std::size_t i = 0; i < zs.size(); ++i) {
    if (!use[i]) continue;
    const double dx = xs[i] - mx, dy = ys[i] - my, dw = 1.0 / zs[i] - mw;
    xx += dx * dx;
    xy += dx * dy;
    yy += dy * dy;
    xw += dx * dw;
    yw += dy * dw;
  }
  const double det = xx * yy - xy * xy;
  if (!(std::abs(det) > 1e-30)) return false;
  p.a = (xw * yy - yw * xy) / det;
  p.b = (yw * xx - xw * xy) / det;
  p.c = mw - p.a * mx - p.b * my;
  return true;
}

// fitPlane, refitted twice without the pixels beyond 4 RMS of the last fit; `use` flags
// those kept, `rms` is their residual RMS. False if singular.
bool fitClipped(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
                std::vector<char>& use, Plane& p, double& rms) {
  use.assign(zs.size(), 1);
  for (int iter = 0; iter < 3; ++iter) {
    if (!fitPlane(xs, ys, zs, use, p)) return false;
    double s2 = 0.0;
    int m = 0;
    for (std::size_t k = 0; k < zs.size(); ++k) {
      if (!use[k]) continue;
      const double r = zs[k] - p.at(xs[k], ys[k]);
      s2 += r * r;
      ++m;
    }
    rms = std::sqrt(s2 / std::max(m, 1));
    if (iter == 2) break;
    for (std::size_t k = 0; k < zs.size(); ++k) use[k] = std::abs(zs[k] - p.at(xs[k], ys[k])) <= 4.0 * rms;
  }
  return true;
}

// 4-connected components of the holes (depth 0) of `d`: each pixel's component size, 0 where valid.
std::vector<int> holeClusterSizes(const DepthImage& d) {
  const int W = d.width, H = d.height;
  const std::size_t n = d.z.size();
  std::vector<int> label(n, -1);
  std::vector<int> sizes;
  std::vector<std::size_t> stack;
  for (std::size_t s = 0; s < n; ++s) {
    if (d.z[s] != 0 || label[s] >= 0) continue;
    const int id = static_cast<int>(sizes.size());
    int count = 0;
    stack.push_back(s);
    label[s] = id;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      ++count;
      const int u = static_cast<int>(i % static_cast<std::size_t>(W));
      const int v = static_cast<int>(i / static_cast<std::size_t>(W));
      const std::array<std::array<int, 2>, 4> nb{{{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}}};
      for (const auto& q : nb) {
        if (q[0] < 0 || q[0] >= W || q[1] < 0 || q[1] >= H) continue;
        const std::size_t j = static_cast<std::size_t>(q[1]) * static_cast<std::size_t>(W) + static_cast<std::size_t>(q[0]);
        if (d.z[j] != 0 || label[j] >= 0) continue;
        label[j] = id;
        stack.push_back(j);
      }
    }
    sizes.push_back(count);
  }
  std::vector<int> out(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (label[i] >= 0) out[i] = sizes[static_cast<std::size_t>(label[i])];
  return out;
}

// Depth steps along one line of pixels (metres, 0 = no depth): see EdgeStats.
struct EdgeCounts {
  std::int64_t steps = 0;
  double invalid = 0, fore = 0, back = 0, mid = 0;  // crossing pixels (a run's two middle windows weigh half each)
  std::vector<double> near, far;
};

void lineEdges(const std::vector<double>& z, const DepthStatsOptions& o, EdgeCounts& c) {
  const int n = static_cast<int>(z.size());
  // The median of the first kSide valid pixels from `start` in direction `dir` (within
  // kSearch pixels), and their spread; false if there are not enough.
  const auto run = [&](int start, int dir, double& med, double& spread) {
    std::array<double, kSide> v{};
    int k = 0;
    for (int i = 0; i < kSearch && k < kSide; ++i) {
      const int p = start + dir * i;
      if (p < 0 || p >= n) break;
      if (z[static_cast<std::size_t>(p)] > 0.0) v[static_cast<std::size_t>(k++)] = z[static_cast<std::size_t>(p)];
    }
    if (k < kSide) return false;
    std::sort(v.begin(), v.end());
    med = 0.5 * (v[1] + v[2]);
    spread = v[3] - v[0];
    return true;
  };
  // Boundary b lies between pixels b and b+1; its crossing pixels are b-1 .. b+2.
  std::vector<char> cand(static_cast<std::size_t>(std::max(n, 0)), 0);
  std::vector<double> near(cand.size()), far(cand.size());
  for (int b = 0; b < n - 1; ++b) {
    double l = 0, r = 0, sl = 0, sr = 0;
    if (!run(b - 2, -1, l, sl) || !run(b + 3, 1, r, sr)) continue;
    const double step = std::abs(r - l);
    if (step < std::max(o.step_min, o.step_rel * std::min(l, r))) continue;
    if (sl > 0.25 * step || sr > 0.25 * step) continue;
    cand[static_cast<std::size_t>(b)] = 1;
    near[static_cast<std::size_t>(b)] = std::min(l, r);
    far[static_cast<std::size_t>(b)] = std::max(l, r);
  }
  for (int b = 0; b < n - 1;) {
    if (!cand[static_cast<std::size_t>(b)]) {
      ++b;
      continue;
    }
    int e = b;
    while (e + 1 < n - 1 && cand[static_cast<std::size_t>(e + 1)]) ++e;
    // The run's middle boundary; for a run of even length the two middle ones, each at half
    // weight: taking the lower would shift every window half a pixel against the scan, so
    // that an edge with its near side first would show more near-side depth than one with
    // its far side first.
    const int m0 = (b + e) / 2;
    const int m1 = (b + e) % 2 == 0 ? m0 : m0 + 1;
    const double w = m1 == m0 ? 1.0 : 0.5;
    ++c.steps;
    c.near.push_back(near[static_cast<std::size_t>(m0)]);
    c.far.push_back(far[static_cast<std::size_t>(m0)]);
    for (int m = m0; m <= m1; ++m) {
      const double zn = near[static_cast<std::size_t>(m)], zf = far[static_cast<std::size_t>(m)];
      for (int p = m - 1; p <= m + 2; ++p) {
        if (p < 0 || p >= n) continue;
        const double zp = z[static_cast<std::size_t>(p)];
        if (zp <= 0.0) {
          c.invalid += w;
          continue;
        }
        const double x = (zp - zn) / (zf - zn);
        if (x < 0.25) c.fore += w;
        else if (x > 0.75) c.back += w;
        else c.mid += w;
      }
    }
    b = e + 1;
  }
}

} // namespace

DepthStats computeDepthStats(const std::vector<const DepthImage*>& frames, const Intrinsics& K, double depth_scale,
                             const DepthStatsOptions& o) {
  if (frames.empty() || frames.size() > 2) throw std::invalid_argument("computeDepthStats: give one or two frames");
  const DepthImage& d0 = *frames[0];
  for (const DepthImage* f : frames)
    if (f->width != d0.width || f->height != d0.height) throw std::invalid_argument("computeDepthStats: frame sizes differ");
  if (o.bin_edges.size() < 2 || o.block < 4) throw std::invalid_argument("computeDepthStats: bad options");
  const int W = d0.width, H = d0.height, B = o.block;
  const std::size_t uW = static_cast<std::size_t>(W);
  const std::size_t n = d0.z.size();
  const double fx = K.fx > 0.0 ? K.fx : o.fx;
  const bool two = frames.size() == 2;
  const std::size_t nbins = o.bin_edges.size() - 1;
  const auto zOf = [&](const DepthImage& d, std::size_t i) { return static_cast<double>(d.z[i]) * depth_scale; };

  // Blocks: plane fit on frame 0, residuals, smoothness, bin.
  const int bw = W / B, bh = H / B;
  std::vector<int> block_bin(static_cast<std::size_t>(bw * bh), -1);  // -1: not smooth
  std::vector<double> block_z(block_bin.size(), 0.0), block_inc(block_bin.size(), 0.0);
  std::vector<double> res(n, kNaN), res1(n, kNaN);
  std::vector<double> xs, ys, zs, xs1, ys1, zs1;
  std::vector<char> use, use1;
  std::vector<std::size_t> idx, idx1;
  for (int by = 0; by < bh; ++by) {
    for (int bx = 0; bx < bw; ++bx) {
      xs.clear();
      ys.clear();
      zs.clear();
      idx.clear();
      bool step = false;
      for (int v = by * B; v < (by + 1) * B; ++v) {
        for (int u = bx * B; u < (bx + 1) * B; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u);
          const double z = zOf(d0, i);
          if (z <= 0.0) continue;
          xs.push_back((u - K.cx) / K.fx);
          ys.push_back((v - K.cy) / K.fy);
          zs.push_back(z);
          idx.push_back(i);
          const auto stepTo = [&](std::size_t j) {
            const double zj = zOf(d0, j);
            return zj > 0.0 && std::abs(zj - z) > std::max(o.step_min, o.step_rel * std::min(z, zj));
          };
          if (u + 1 < (bx + 1) * B && stepTo(i + 1)) step = true;
          if (v + 1 < (by + 1) * B && stepTo(i + uW)) step = true;
        }
      }
      if (step || static_cast<double>(zs.size()) < o.min_valid * B * B) continue;
      Plane p;
      double rms = 0.0;
      if (!fitClipped(xs, ys, zs, use, p, rms)) continue;
      const double zmed = median(zs);
      if (rms > o.max_rms_factor * intelDepthSigma(zmed, 0.08, fx, o.baseline)) continue;
      const auto it = std::upper_bound(o.bin_edges.begin(), o.bin_edges.end(), zmed);
      if (it == o.bin_edges.begin() || it == o.bin_edges.end()) continue;
      const std::size_t bi = static_cast<std::size_t>(by * bw + bx);
      block_bin[bi] = static_cast<int>(it - o.bin_edges.begin()) - 1;
      block_z[bi] = zmed;
      // Incidence at the block's centre: the plane's normal is (a, b, c) in camera coordinates.
      const double xc = ((bx + 0.5) * B - K.cx) / K.fx, yc = ((by + 0.5) * B - K.cy) / K.fy;
      const double nn = std::sqrt(p.a * p.a + p.b * p.b + p.c * p.c);
      const double rr = std::sqrt(xc * xc + yc * yc + 1.0);
      block_inc[bi] = std::acos(std::min(1.0, std::abs(p.a * xc + p.b * yc + p.c) / (nn * rr))) * 180.0 / std::numbers::pi;
      for (std::size_t k = 0; k < zs.size(); ++k)
        if (use[k]) res[idx[k]] = zs[k] - p.at(xs[k], ys[k]);
      // The second frame's residual about its own plane, on the pixels the first one kept.
      if (two) {
        xs1.clear();
        ys1.clear();
        zs1.clear();
        idx1.clear();
        for (std::size_t k = 0; k < zs.size(); ++k) {
          const double z1 = zOf(*frames[1], idx[k]);
          if (!use[k] || z1 <= 0.0) continue;
          xs1.push_back(xs[k]);
          ys1.push_back(ys[k]);
          zs1.push_back(z1);
          idx1.push_back(idx[k]);
        }
        Plane p1;
        double rms1 = 0.0;
        if (static_cast<double>(zs1.size()) >= o.min_valid * B * B && fitClipped(xs1, ys1, zs1, use1, p1, rms1))
          for (std::size_t k = 0; k < zs1.size(); ++k)
            if (use1[k]) res1[idx1[k]] = zs1[k] - p1.at(xs1[k], ys1[k]);
      }
    }
  }
  const auto binAt = [&](int u, int v) {
    const int bx = u / B, by = v / B;
    if (bx >= bw || by >= bh) return -1;
    return block_bin[static_cast<std::size_t>(by * bw + bx)];
  };

  // Temporal differences, clipped per bin at 5 robust σ.
  std::vector<double> dif(n, kNaN);
  std::vector<double> clip(nbins, std::numeric_limits<double>::infinity());
  if (two) {
    const DepthImage& d1 = *frames[1];
    std::vector<std::vector<double>> absd(nbins);
    for (int v = 0; v < bh * B; ++v)
      for (int u = 0; u < bw * B; ++u) {
        const int b = binAt(u, v);
        const std::size_t i = static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u);
        if (b < 0 || d0.z[i] == 0 || d1.z[i] == 0) continue;
        const double dd = zOf(d0, i) - zOf(d1, i);
        dif[i] = dd;
        absd[static_cast<std::size_t>(b)].push_back(std::abs(dd));
      }
    for (std::size_t b = 0; b < nbins; ++b)
      if (!absd[b].empty()) clip[b] = 5.0 * 1.4826 * std::max(median(absd[b]), 0.5 * depth_scale);
    for (int v = 0; v < bh * B; ++v)
      for (int u = 0; u < bw * B; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u);
        const int b = binAt(u, v);
        if (b >= 0 && std::abs(dif[i]) > clip[static_cast<std::size_t>(b)]) dif[i] = kNaN;
      }
  }

  DepthStats out;
  out.frames = static_cast<int>(frames.size());
  out.bins.resize(nbins);
  struct Acc {
    double r2 = 0, rr = 0, rp = 0, d2 = 0, dd = 0, dp = 0, d8 = 0, dp8 = 0, s00 = 0, s01 = 0, s11 = 0;
    std::int64_t nr = 0, nd = 0;
    std::vector<double> z, inc;
  };
  std::vector<Acc> acc(nbins);
  for (std::size_t bi = 0; bi < block_bin.size(); ++bi) {
    if (block_bin[bi] < 0) continue;
    acc[static_cast<std::size_t>(block_bin[bi])].z.push_back(block_z[bi]);
    acc[static_cast<std::size_t>(block_bin[bi])].inc.push_back(block_inc[bi]);
  }
  // Pairs within one block (so that each residual is about its own plane).
  for (int v = 0; v < bh * B; ++v) {
    for (int u = 0; u < bw * B; ++u) {
      const int b = binAt(u, v);
      if (b < 0) continue;
      Acc& a = acc[static_cast<std::size_t>(b)];
      const std::size_t i = static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u);
      if (!std::isnan(res[i])) {
        a.r2 += static_cast<double>(res[i]) * res[i];
        ++a.nr;
        if (two && !std::isnan(res1[i])) {
          a.s01 += res[i] * res1[i];
          a.s00 += res[i] * res[i];
          a.s11 += res1[i] * res1[i];
        }
      }
      if (!std::isnan(dif[i])) {
        a.d2 += static_cast<double>(dif[i]) * dif[i];
        ++a.nd;
      }
      const auto pair = [&](std::size_t j) {
        if (!std::isnan(res[i]) && !std::isnan(res[j])) {
          a.rr += static_cast<double>(res[i]) * res[j];
          a.rp += 0.5 * (static_cast<double>(res[i]) * res[i] + static_cast<double>(res[j]) * res[j]);
        }
        if (!std::isnan(dif[i]) && !std::isnan(dif[j])) {
          a.dd += static_cast<double>(dif[i]) * dif[j];
          a.dp += 0.5 * (static_cast<double>(dif[i]) * dif[i] + static_cast<double>(dif[j]) * dif[j]);
        }
      };
      if ((u + 1) % B != 0) pair(i + 1);
      if ((v + 1) % B != 0) pair(i + uW);
      const auto pair8 = [&](std::size_t j) {
        if (!std::isnan(dif[i]) && !std::isnan(dif[j])) {
          a.d8 += static_cast<double>(dif[i]) * dif[j];
          a.dp8 += 0.5 * (static_cast<double>(dif[i]) * dif[i] + static_cast<double>(dif[j]) * dif[j]);
        }
      };
      constexpr int kLag = 8;
      if (u % B + kLag < B) pair8(i + kLag);
      if (v % B + kLag < B) pair8(i + kLag * uW);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t b = 0; b < nbins; ++b) {
    DepthBinStats& s = out.bins[b];
    const Acc& a = acc[b];
    s.z_lo = o.bin_edges[b];
    s.z_hi = o.bin_edges[b + 1];
    s.blocks = static_cast<int>(a.z.size());
    s.pixels = a.nr;
    s.z_median = a.z.empty() ? nan : median(a.z);
    s.incidence_deg = a.inc.empty() ? nan : median(a.inc);
    s.sigma_plane = a.nr > 0 ? std::sqrt(a.r2 / static_cast<double>(a.nr)) : nan;
    s.lag1 = a.rp > 0 ? a.rr / a.rp : nan;
    s.sigma_temporal = a.nd > 0 ? std::sqrt(a.d2 / static_cast<double>(a.nd) / 2.0) : nan;
    s.lag1_temporal = a.dp > 0 ? a.dd / a.dp : nan;
    s.lag8_temporal = a.dp8 > 0 ? a.d8 / a.dp8 : nan;
    s.static_fraction = a.s00 > 0 && a.s11 > 0 ? a.s01 / std::sqrt(a.s00 * a.s11) : nan;
    s.sigma_formula = a.z.empty() ? nan : intelDepthSigma(s.z_median, 0.08, fx, o.baseline);
    const double sig = two ? s.sigma_temporal : s.sigma_plane;
    s.subpixel_effective = a.z.empty() ? nan : 0.08 * sig / s.sigma_formula;
    s.sigma_patch = nan;
    if (a.z.empty()) continue;
    // Ball-sized square patches on a grid of half their side, wholly on this bin's smooth blocks, >= 80 % measured.
    const double r_px = 0.5 * o.ball_diameter * fx / s.z_median;
    s.patch_pixels = static_cast<int>(std::lround(std::numbers::pi * r_px * r_px));
    const int side = std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(s.patch_pixels)))));
    double m2 = 0.0;
    int np = 0;
    const int stride = std::max(1, side / 2);  // half-overlapping, so that narrow regions hold some
    for (int v0 = 0; v0 + side <= bh * B; v0 += stride) {
      for (int u0 = 0; u0 + side <= bw * B; u0 += stride) {
        bool inside = true;
        for (int v = v0; v < v0 + side && inside; v += std::max(1, std::min(side - 1, B / 2)))
          for (int u = u0; u < u0 + side && inside; u += std::max(1, std::min(side - 1, B / 2)))
            inside = binAt(u, v) == static_cast<int>(b);
        inside = inside && binAt(u0 + side - 1, v0) == static_cast<int>(b) &&
                 binAt(u0, v0 + side - 1) == static_cast<int>(b) &&
                 binAt(u0 + side - 1, v0 + side - 1) == static_cast<int>(b);
        if (!inside) continue;
        double sum = 0.0;
        int cnt = 0;
        for (int v = v0; v < v0 + side; ++v)
          for (int u = u0; u < u0 + side; ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u);
            const double x = two ? dif[i] / std::numbers::sqrt2 : res[i];
            if (std::isnan(x)) continue;
            sum += x;
            ++cnt;
          }
        if (cnt < 0.8 * side * side) continue;
        const double mean = sum / cnt;
        m2 += mean * mean;
        ++np;
      }
    }
    s.patches = np;
    s.sigma_patch = np > 0 ? std::sqrt(m2 / np) : nan;
  }

  // Holes on smooth surfaces: blocks smooth with all eight neighbours smooth.
  std::vector<char> hole_area(block_bin.size(), 0);
  const int er = o.hole_margin_blocks;
  for (int by = er; by + er < bh; ++by)
    for (int bx = er; bx + er < bw; ++bx) {
      bool all = true;
      for (int dy = -er; dy <= er; ++dy)
        for (int dx = -er; dx <= er; ++dx) all = all && block_bin[static_cast<std::size_t>((by + dy) * bw + bx + dx)] >= 0;
      hole_area[static_cast<std::size_t>(by * bw + bx)] = all;
    }
  std::int64_t area = 0, holes = 0, clustered = 0;
  double clusters = 0.0;
  EdgeCounts ec;
  for (const DepthImage* f : frames) {
    const std::vector<int> sizes = holeClusterSizes(*f);
    for (int v = 0; v < bh * B; ++v)
      for (int u = 0; u < bw * B; ++u) {
        if (!hole_area[static_cast<std::size_t>((v / B) * bw + u / B)]) continue;
        const std::size_t i = static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u);
        ++area;
        if (f->z[i] != 0) continue;
        ++holes;
        if (sizes[i] >= kClusterPixels) {
          ++clustered;
          clusters += 1.0 / sizes[i];  // a cluster wholly in the area adds up to 1
        }
      }
    // Edges along rows and columns.
    std::vector<double> line;
    for (int v = 0; v < H; ++v) {
      line.resize(uW);
      for (int u = 0; u < W; ++u) line[static_cast<std::size_t>(u)] = zOf(*f, static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u));
      lineEdges(line, o, ec);
    }
    for (int u = 0; u < W; ++u) {
      line.resize(static_cast<std::size_t>(H));
      for (int v = 0; v < H; ++v) line[static_cast<std::size_t>(v)] = zOf(*f, static_cast<std::size_t>(v) * uW + static_cast<std::size_t>(u));
      lineEdges(line, o, ec);
    }
  }
  out.smooth_pixels = area / static_cast<std::int64_t>(frames.size());
  out.hole_fraction = area > 0 ? static_cast<double>(holes) / static_cast<double>(area) : nan;
  out.hole_cluster_fraction = holes > 0 ? static_cast<double>(clustered) / static_cast<double>(holes) : nan;
  out.hole_cluster_mean_pixels = clusters > 0.0 ? static_cast<double>(clustered) / clusters : nan;
  const double px = ec.invalid + ec.fore + ec.back + ec.mid;
  out.edges.steps = ec.steps;
  out.edges.pixels = std::llround(px);
  if (px > 0.0) {
    out.edges.invalid = ec.invalid / px;
    out.edges.foreground = ec.fore / px;
    out.edges.background = ec.back / px;
    out.edges.intermediate = ec.mid / px;
    out.edges.near_median = median(ec.near);
    out.edges.far_median = median(ec.far);
  }
  return out;
}

namespace {

constexpr int kPairs = 3;  // rendered frame pairs per range

// The renderer looking level along +x from 2.5 m above the felt, yawed by `yaw_deg`, at a
// felt wall `wall_x` ahead that fills the view (5 m tall, the felt 30 m wide).
void wallScene(CameraConfig& cam, SimConfig& sim, double wall_x, double yaw_deg) {
  cam.position = {0.0, 0.0, 2.5};
  cam.pitch_deg = 0.0;
  cam.roll_deg = 0.0;
  cam.yaw_deg = yaw_deg;
  sim.render.walls = true;
  sim.render.wall_height = 5.0;
  sim.render.felt_x_min = -1.0;
  sim.render.felt_x_max = wall_x;
  sim.render.felt_y_min = -15.0;
  sim.render.felt_y_max = 15.0;
  sim.render.sun_patches = 0;
  // Depth alone: the colour image's per-frame draws (unpaired frames, gain drift) would
  // shift the depth noise's realisation on the frames' random stream, and distractors stand
  // in the scene.
  sim.render.distractors = 0;
  sim.render.unpaired_probability = 0.0;
  sim.render.gain_drift = 0.0;
  sim.render.white_balance_drift = 0.0;
}

// Statistics of two rendered frames; with `narrow`, also those of blocks within 10 % of
// `z_narrow` alone (a yawed wall spans many depths; its figures are compared at the real
// bin's median depth).
DepthStats twoFrames(const CameraConfig& cam, const SimConfig& sim, const Scene& scene, std::uint64_t seed,
                     std::uint64_t stream, const DepthStatsOptions& o, double z_narrow = 0.0,
                     DepthBinStats* narrow = nullptr) {
  D435Renderer r(cam, sim);
  Rng rng = Rng::stream(seed, stream);
  RgbdFrame f0, f1;
  r.render(scene, 0.0, 0, rng, f0);
  r.render(scene, 1.0 / cam.rate, 1, rng, f1);
  if (narrow != nullptr) {
    DepthStatsOptions on = o;
    on.bin_edges = {0.9 * z_narrow, 1.1 * z_narrow};
    *narrow = computeDepthStats({&f0.depth, &f1.depth}, cam.depth, f0.depth_scale, on).bins[0];
  }
  return computeDepthStats({&f0.depth, &f1.depth}, cam.depth, f0.depth_scale, o);
}

} // namespace

DepthStats renderedDepthStats(const DepthStats& real, const CameraConfig& camera, const SimConfig& sim,
                              std::uint64_t seed, const DepthStatsOptions& o) {
  DepthStats out;
  out.frames = 2;
  out.bins = real.bins;
  const std::vector<BallState> no_balls;
  Scene empty;
  empty.balls = &no_balls;
  double area = 0.0, holes = 0.0, clustered = 0.0, clusters = 0.0;
  for (std::size_t b = 0; b < real.bins.size(); ++b) {
    DepthBinStats& s = out.bins[b];
    if (real.bins[b].blocks == 0) {
      s = DepthBinStats{};
      s.z_lo = real.bins[b].z_lo;
      s.z_hi = real.bins[b].z_hi;
      continue;
    }
    CameraConfig cam = camera;
    SimConfig sc = sim;
    const double inc = real.bins[b].incidence_deg;
    const std::string name = camera.name;
    wallScene(cam, sc, real.bins[b].z_median * std::cos(inc * std::numbers::pi / 180.0), inc);
    // kPairs pairs of frames, so that the rendered figures' own sampling error (correlated
    // noise has few independent samples in a narrow band) stays well inside the tolerances.
    DepthBinStats acc;
    double w = 0.0;
    for (int k = 0; k < kPairs; ++k) {
      DepthBinStats one;
      cam.name = name + "/" + std::to_string(k);  // each pair its own camera: its own fixed pattern
      const DepthStats r = twoFrames(cam, sc, empty, seed, 100 + b + 1000 * static_cast<std::uint64_t>(k), o,
                                     real.bins[b].z_median, &one);
      if (k == 0) acc = one;
      if (one.blocks > 0) {
        const double n = static_cast<double>(one.blocks);
        const auto sq = [](double x) { return x * x; };
        if (k == 0) {
          acc.sigma_plane = acc.sigma_temporal = acc.sigma_patch = acc.lag1 = acc.lag1_temporal = 0.0;
          acc.lag8_temporal = 0.0;
          acc.static_fraction = 0.0;
          acc.blocks = 0;
          acc.patches = 0;
        }
        acc.sigma_plane += n * sq(one.sigma_plane);
        acc.sigma_temporal += n * sq(one.sigma_temporal);
        acc.sigma_patch += one.patches > 0 ? n * sq(one.sigma_patch) : 0.0;
        acc.lag1 += n * one.lag1;
        acc.lag1_temporal += n * one.lag1_temporal;
        acc.lag8_temporal += n * one.lag8_temporal;
        acc.static_fraction += n * one.static_fraction;
        acc.blocks += one.blocks;
        acc.patches += one.patches;
        w += n;
      }
      const double a = static_cast<double>(r.smooth_pixels) * 2.0;
      area += a;
      if (a > 0.0 && !std::isnan(r.hole_fraction)) {
        const double h = r.hole_fraction * a;
        holes += h;
        if (!std::isnan(r.hole_cluster_fraction)) {
          clustered += r.hole_cluster_fraction * h;
          if (r.hole_cluster_mean_pixels > 0.0) clusters += r.hole_cluster_fraction * h / r.hole_cluster_mean_pixels;
        }
      }
    }
    if (w > 0.0) {
      acc.sigma_plane = std::sqrt(acc.sigma_plane / w);
      acc.sigma_temporal = std::sqrt(acc.sigma_temporal / w);
      acc.sigma_patch = acc.patches > 0 ? std::sqrt(acc.sigma_patch / w) : std::numeric_limits<double>::quiet_NaN();
      acc.lag1 /= w;
      acc.lag1_temporal /= w;
      acc.lag8_temporal /= w;
      acc.static_fraction /= w;
      acc.subpixel_effective = 0.08 * acc.sigma_temporal / acc.sigma_formula;
    }
    s = acc;
    s.z_lo = real.bins[b].z_lo;
    s.z_hi = real.bins[b].z_hi;
  }
  out.smooth_pixels = static_cast<std::int64_t>(area / (2.0 * kPairs));
  out.hole_fraction = area > 0.0 ? holes / area : std::numeric_limits<double>::quiet_NaN();
  out.hole_cluster_fraction = holes > 0.0 ? clustered / holes : std::numeric_limits<double>::quiet_NaN();
  out.hole_cluster_mean_pixels = clusters > 0.0 ? clustered / clusters : std::numeric_limits<double>::quiet_NaN();

  // Edges: posts and a bar at the real steps' near depth before a wall at their far depth.
  if (real.edges.steps > 0) {
    CameraConfig cam = camera;
    SimConfig sc = sim;
    const double zn = real.edges.near_median, zf = real.edges.far_median;
    wallScene(cam, sc, zf, 0.0);
    Scene posts = empty;
    const double half = 0.04 * zn;  // about 16 px wide at any depth
    for (int k = -4; k <= 4; ++k)
      posts.arm.push_back({Vec2(zn + half, 0.2 * zn * k), 0.0, Vec2(half, half), 5.0, 0.0});
    posts.arm.push_back({Vec2(zn + half, 0.0), 0.0, Vec2(half, 5.0), 2.5 - 0.25 * zn, 2.5 - 0.35 * zn});
    posts.arm.push_back({Vec2(zn + half, 0.0), 0.0, Vec2(half, 5.0), 2.5 + 0.35 * zn, 2.5 + 0.25 * zn});
    out.edges = twoFrames(cam, sc, posts, seed, 99, o).edges;
  }
  return out;
}

std::vector<DepthStatCheck> compareDepthStats(const DepthStats& real, const DepthStats& rendered, double z_min,
                                              double z_max, int min_blocks) {
  std::vector<DepthStatCheck> out;
  const auto add = [&](const std::string& name, double range, double a, double b, double tol, bool factor) {
    if (std::isnan(a)) return;
    DepthStatCheck c;
    c.statistic = name;
    c.range_m = range;
    c.real = a;
    c.rendered = b;
    c.ratio = a != 0.0 ? b / a : std::numeric_limits<double>::quiet_NaN();
    c.tolerance = tol;
    c.factor = factor;
    c.pass = !std::isnan(b) && (factor ? (b <= a * tol && b >= a / tol) : std::abs(b - a) <= tol * std::abs(a));
    out.push_back(c);
  };
  for (std::size_t b = 0; b < real.bins.size() && b < rendered.bins.size(); ++b) {
    const DepthBinStats& r = real.bins[b];
    const DepthBinStats& s = rendered.bins[b];
    if (r.blocks < min_blocks || !(r.z_median >= z_min && r.z_median <= z_max)) continue;
    add("sigma_plane_mm", r.z_median, 1e3 * r.sigma_plane, 1e3 * s.sigma_plane, 0.25, false);
    add("sigma_temporal_mm", r.z_median, 1e3 * r.sigma_temporal, 1e3 * s.sigma_temporal, 0.25, false);
    add("lag1", r.z_median, r.lag1, s.lag1, 0.25, false);
    add("lag1_temporal", r.z_median, r.lag1_temporal, s.lag1_temporal, 0.25, false);
    add("lag8_temporal", r.z_median, r.lag8_temporal, s.lag8_temporal, 0.25, false);
    add("static_fraction", r.z_median, r.static_fraction, s.static_fraction, 0.25, false);
    if (r.patches > 0) add("sigma_patch_mm", r.z_median, 1e3 * r.sigma_patch, 1e3 * s.sigma_patch, 1.5, true);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  add("hole_fraction_pct", nan, 100.0 * real.hole_fraction, 100.0 * rendered.hole_fraction, 0.25, false);
  add("hole_clustered_pct", nan, 100.0 * real.hole_cluster_fraction, 100.0 * rendered.hole_cluster_fraction, 0.25,
      false);
  add("hole_cluster_mean_px", nan, real.hole_cluster_mean_pixels, rendered.hole_cluster_mean_pixels, 0.25, false);
  if (real.edges.pixels > 0) {
    add("edge_invalid_pct", nan, 100.0 * real.edges.invalid, 100.0 * rendered.edges.invalid, 0.25, false);
    add("edge_foreground_pct", nan, 100.0 * real.edges.foreground, 100.0 * rendered.edges.foreground, 0.25, false);
    add("edge_background_pct", nan, 100.0 * real.edges.background, 100.0 * rendered.edges.background, 0.25, false);
    add("edge_intermediate_pct", nan, 100.0 * real.edges.intermediate, 100.0 * rendered.edges.intermediate, 0.25,
        false);
  }
  return out;
}

} // namespace gk
