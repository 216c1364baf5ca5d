#include "synth/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "synth/random.h"

namespace lmsckf::synth {
namespace {

// Box-local coordinates of a world vector (rotation about z by -yaw).
inline Eigen::Vector3d toLocal(double c, double s, const Eigen::Vector3d& v) {
  return Eigen::Vector3d(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z());
}
inline Eigen::Vector3d toWorld(double c, double s, const Eigen::Vector3d& v) {
  return Eigen::Vector3d(c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z());
}

// In-surface coordinates for a face of axis a: walls get (horizontal, -z)
// so photos stand upright, floor/ceiling (x, y).
inline void faceCoords(int axis, const Eigen::Vector3d& p, double& s, double& t) {
  if (axis == 0) {
    s = p.y(), t = -p.z();
  } else if (axis == 1) {
    s = p.x(), t = -p.z();
  } else {
    s = p.x(), t = p.y();
  }
}

SurfaceMaterial randomMaterial(std::mt19937_64& rng, int texture_count, double scale_lo, double scale_hi, float gain_lo,
                               float gain_hi) {
  SurfaceMaterial m;
  m.texture = static_cast<int>(rng() % static_cast<uint64_t>(std::max(1, texture_count)));
  m.scale_m = uniform(rng, scale_lo, scale_hi);
  m.offset_u = uniform(rng, 0.0, 1.0);
  m.offset_v = uniform(rng, 0.0, 1.0);
  m.gain = static_cast<float>(uniform(rng, gain_lo, gain_hi));
  m.bias = static_cast<float>(uniform(rng, 0.02, 0.12));
  return m;
}

}  // namespace

void SceneBox::finalize() {
  cos_yaw = std::cos(yaw);
  sin_yaw = std::sin(yaw);
  radius = half.norm();
}

double SceneBox::distance(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3d q = toLocal(std::cos(yaw), std::sin(yaw), p_W - center);
  const Eigen::Vector3d d = (q.cwiseAbs() - half).cwiseMax(0.0);
  return d.norm();
}

Scene Scene::build(const std::vector<Eigen::Vector3d>& path_W, const SceneConfig& cfg, int texture_count,
                   uint64_t seed) {
  Scene sc;
  sc.ambient_ = cfg.ambient;
  std::mt19937_64 rng(deriveSeed(seed, 0x5CE4E));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : path_W) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  if (path_W.empty()) lo.setZero(), hi.setZero();
  for (int i = 0; i < 2; ++i) {
    lo(i) -= cfg.wall_margin_m, hi(i) += cfg.wall_margin_m;
    const double grow = cfg.min_room_size_m - (hi(i) - lo(i));
    if (grow > 0.0) lo(i) -= 0.5 * grow, hi(i) += 0.5 * grow;
  }
  lo.z() -= cfg.floor_margin_m;
  hi.z() += cfg.ceiling_margin_m;
  hi.z() = std::max(hi.z(), lo.z() + 2.6);

  sc.room_.center = 0.5 * (lo + hi);
  sc.room_.half = 0.5 * (hi - lo);
  sc.room_.finalize();
  for (int f = 0; f < 4; ++f) sc.room_.faces[f] = randomMaterial(rng, texture_count, 1.8, 3.0, 0.5f, 0.8f);
  sc.room_.faces[4] = randomMaterial(rng, texture_count, 1.2, 2.0, 0.45f, 0.7f);   // floor
  sc.room_.faces[5] = randomMaterial(rng, texture_count, 2.5, 4.0, 0.35f, 0.55f);  // ceiling

  auto clear = [&](const SceneBox& b) {
    for (const auto& p : path_W)
      if (b.distance(p) < cfg.clearance_m) return false;
    return true;
  };
  auto inside = [&](const SceneBox& b) {
    const double r = std::hypot(b.half.x(), b.half.y());
    return b.center.x() - r > lo.x() + 0.02 && b.center.x() + r < hi.x() - 0.02 && b.center.y() - r > lo.y() + 0.02 &&
           b.center.y() + r < hi.y() - 0.02;
  };
  const double room_h = hi.z() - lo.z();
  for (int placed = 0, attempt = 0; placed < cfg.objects && attempt < 400 * std::max(1, cfg.objects); ++attempt) {
    SceneBox b;
    const double kind = uniform(rng, 0.0, 1.0);
    // Each size and position draws z first, then y, then x: see drawVector3.
    if (kind < 0.5) {  // crate
      const double hz = uniform(rng, 0.2, 0.5), hy = uniform(rng, 0.2, 0.6);
      b.half = Eigen::Vector3d(uniform(rng, 0.2, 0.6), hy, hz);
    } else if (kind < 0.8) {  // cabinet / shelf
      const double hz = uniform(rng, 0.5, 1.1), hy = uniform(rng, 0.2, 0.4);
      b.half = Eigen::Vector3d(uniform(rng, 0.3, 0.9), hy, hz);
    } else {  // pillar, floor to ceiling
      const double w = uniform(rng, 0.12, 0.3);
      b.half = Eigen::Vector3d(w, w, 0.5 * room_h - 0.001);
    }
    b.half.z() = std::min(b.half.z(), 0.5 * room_h - 0.001);
    b.yaw = uniform(rng, -0.8, 0.8);
    const double cy = uniform(rng, lo.y(), hi.y());
    b.center = Eigen::Vector3d(uniform(rng, lo.x(), hi.x()), cy, lo.z() + b.half.z());
    // Some crates are stacked on a virtual shelf height, for depth variety in z.
    if (kind < 0.15) b.center.z() += uniform(rng, 0.3, 1.0);
    b.finalize();
    if (!inside(b) || !clear(b)) continue;
    const int tex_for_box = static_cast<int>(rng() % static_cast<uint64_t>(std::max(1, texture_count)));
    for (auto& f : b.faces) {
      f = randomMaterial(rng, texture_count, 0.6, 1.4, 0.55f, 0.9f);
      if (uniform(rng, 0.0, 1.0) < 0.6) f.texture = tex_for_box;  // mostly one texture per object
    }
    sc.objects_.push_back(b);
    ++placed;
  }
  // Posters: thin panels on the walls.
  for (int i = 0, attempt = 0; i < cfg.posters && attempt < 50 * std::max(1, cfg.posters); ++attempt) {
    SceneBox b;
    const int wall = static_cast<int>(rng() % 4ULL);
    const double w = uniform(rng, 0.3, 0.8), h = uniform(rng, 0.25, 0.6);
    b.center.z() = uniform(rng, lo.z() + 0.6 + h, std::max(lo.z() + 0.7 + h, hi.z() - 0.3 - h));
    if (wall < 2) {
      b.half = Eigen::Vector3d(0.015, w, h);
      b.center.x() = wall == 0 ? lo.x() + 0.015 : hi.x() - 0.015;
      b.center.y() = uniform(rng, lo.y() + w, hi.y() - w);
    } else {
      b.half = Eigen::Vector3d(w, 0.015, h);
      b.center.y() = wall == 2 ? lo.y() + 0.015 : hi.y() - 0.015;
      b.center.x() = uniform(rng, lo.x() + w, hi.x() - w);
    }
    b.finalize();
    if (!clear(b)) continue;
    const SurfaceMaterial m =
        randomMaterial(rng, texture_count, 2.0 * std::max(w, h), 2.0 * std::max(w, h) + 0.01, 0.6f, 0.95f);
    for (auto& f : b.faces) f = m;
    sc.objects_.push_back(b);
    ++i;
  }
  // Ceiling lights on a jittered grid with uneven intensities.
  const int nx = std::max(1, static_cast<int>(std::round((hi.x() - lo.x()) / cfg.light_spacing_m)));
  const int ny = std::max(1, static_cast<int>(std::round((hi.y() - lo.y()) / cfg.light_spacing_m)));
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      PointLight l;
      const double jitter_y = uniform(rng, -0.25, 0.25);  // y first, then x: see drawVector3
      const double jitter_x = uniform(rng, -0.25, 0.25);
      l.p_W = Eigen::Vector3d(lo.x() + (ix + 0.5 + jitter_x) * (hi.x() - lo.x()) / nx,
                              lo.y() + (iy + 0.5 + jitter_y) * (hi.y() - lo.y()) / ny, hi.z() - 0.25);
      l.intensity = uniform(rng, 0.4, 1.4);
      l.falloff_m = uniform(rng, 2.0, 3.5);
      sc.lights_.push_back(l);
    }
  }
  sc.finalizeGeometry();
  return sc;
}

void Scene::finalizeGeometry() {
  geom_.clear();
  for (const SceneBox& b : objects_) {
    geom_.push_back({static_cast<float>(b.center.x()), static_cast<float>(b.center.y()),
                     static_cast<float>(b.center.z()), static_cast<float>(b.radius * 1.0001 + 1e-4),
                     static_cast<float>((b.radius * 1.0001 + 1e-4) * (b.radius * 1.0001 + 1e-4)),
                     static_cast<float>(b.cos_yaw), static_cast<float>(b.sin_yaw),
                     static_cast<float>(b.half.x() + 1e-5), static_cast<float>(b.half.y() + 1e-5),
                     static_cast<float>(b.half.z() + 1e-5)});
  }
  light_geom_.clear();
  for (const PointLight& l : lights_) {
    light_geom_.push_back({static_cast<float>(l.p_W.x()), static_cast<float>(l.p_W.y()), static_cast<float>(l.p_W.z()),
                           static_cast<float>(l.intensity), static_cast<float>(1.0 / (l.falloff_m * l.falloff_m))});
  }
}

double Scene::minClearance(const std::vector<Eigen::Vector3d>& path_W) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& b : objects_)
    for (const auto& p : path_W) best = std::min(best, b.distance(p));
  return best;
}

std::vector<int> Scene::objectsInFrustum(const Eigen::Matrix3d& R_W_C, const Eigen::Vector3d& p_W_C, double x_lo,
                                         double x_hi, double y_lo, double y_hi) const {
  // Inward normals of the four side planes through the optical centre.
  const Eigen::Vector3d planes[4] = {
      Eigen::Vector3d(1.0, 0.0, -x_lo).normalized(), Eigen::Vector3d(-1.0, 0.0, x_hi).normalized(),
      Eigen::Vector3d(0.0, 1.0, -y_lo).normalized(), Eigen::Vector3d(0.0, -1.0, y_hi).normalized()};
  std::vector<int> out;
  for (size_t i = 0; i < objects_.size(); ++i) {
    const Eigen::Vector3d c = R_W_C.transpose() * (objects_[i].center - p_W_C);
    const double r = objects_[i].radius + 0.01;
    bool inside = c.z() > -r;
    for (int k = 0; k < 4 && inside; ++k) inside = planes[k].dot(c) > -r;
    if (inside) out.push_back(static_cast<int>(i));
  }
  return out;
}

bool Scene::intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, SceneHit& hit,
                      const std::vector<int>* candidates) const {
  double best = std::numeric_limits<double>::infinity();
  int best_axis = -1;
  bool best_neg = false;  // local face on the negative side
  const SceneBox* best_box = nullptr;

  // Room, seen from inside: the exit face.
  {
    const Eigen::Vector3d q = o - room_.center;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d(a)) < 1e-12) continue;
      const double t = d(a) > 0.0 ? (room_.half(a) - q(a)) / d(a) : (-room_.half(a) - q(a)) / d(a);
      if (t > 1e-6 && t < best) best = t, best_axis = a, best_neg = d(a) < 0.0, best_box = &room_;
    }
  }
  // Objects: slab test in box coordinates, searched in single precision over
  // the compact copies; the winner's entry distance is recomputed in double.
  {
    const float ox = static_cast<float>(o.x()), oy = static_cast<float>(o.y()), oz = static_cast<float>(o.z());
    const float dx = static_cast<float>(d.x()), dy = static_cast<float>(d.y()), dz = static_cast<float>(d.z());
    float best_f = static_cast<float>(std::min(best, 1e30));
    int best_i = -1;
    const size_t count = candidates ? candidates->size() : geom_.size();
    for (size_t j = 0; j < count; ++j) {
      const size_t i = candidates ? static_cast<size_t>((*candidates)[j]) : j;
      const BoxGeom& g = geom_[i];
      const float ocx = g.cx - ox, ocy = g.cy - oy, ocz = g.cz - oz;
      const float tca = ocx * dx + ocy * dy + ocz * dz;
      if (tca + g.r < 0.0f || tca - g.r > best_f) continue;
      if (ocx * ocx + ocy * ocy + ocz * ocz - tca * tca > g.r2) continue;
      // Ray in box coordinates (q = -oc rotated by -yaw).
      const float q[3] = {-(g.c * ocx + g.s * ocy), -(-g.s * ocx + g.c * ocy), -ocz};
      const float dl[3] = {g.c * dx + g.s * dy, -g.s * dx + g.c * dy, dz};
      const float h[3] = {g.hx, g.hy, g.hz};
      float tn = -1e30f, tf = 1e30f;
      bool miss = false;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(dl[a]) < 1e-12f) {
          if (std::abs(q[a]) > h[a]) miss = true;
          continue;
        }
        const float inv = 1.0f / dl[a];
        float t1 = (-h[a] - q[a]) * inv, t2 = (h[a] - q[a]) * inv;
        if (t1 > t2) std::swap(t1, t2);
        tn = std::max(tn, t1);
        tf = std::min(tf, t2);
      }
      if (miss || tn > tf || tn <= 1e-6f || tn >= best_f) continue;
      best_f = tn, best_i = static_cast<int>(i);
    }
    if (best_i >= 0) {
      // Exact entry (double) for the chosen box: the largest slab entry.
      const SceneBox& b = objects_[best_i];
      const Eigen::Vector3d q = toLocal(b.cos_yaw, b.sin_yaw, o - b.center), dl = toLocal(b.cos_yaw, b.sin_yaw, d);
      double tn = -std::numeric_limits<double>::infinity();
      int axis = -1;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(dl(a)) < 1e-12) continue;
        const double t1 = std::min((-b.half(a) - q(a)) / dl(a), (b.half(a) - q(a)) / dl(a));
        if (t1 > tn) tn = t1, axis = a;
      }
      if (axis >= 0 && tn > 1e-6 && tn < best) best = tn, best_axis = axis, best_neg = dl(axis) > 0.0, best_box = &b;
    }
  }
  // Markers (spheres).
  const MarkerSphere* best_marker = nullptr;
  for (const MarkerSphere& m : markers_) {
    const Eigen::Vector3d oc = o - m.center_W;
    const double bq = oc.dot(d), cq = oc.squaredNorm() - m.radius_m * m.radius_m;
    const double disc = bq * bq - cq;
    if (disc < 0.0) continue;
    const double t = -bq - std::sqrt(disc);
    if (t > 1e-6 && t < best) best = t, best_marker = &m;
  }
  if (!std::isfinite(best)) return false;
  hit.t = best;
  hit.p_W = o + best * d;
  if (best_marker) {
    hit.material = nullptr;
    hit.n_W = (hit.p_W - best_marker->center_W).normalized();
    hit.marker_reflectance = best_marker->reflectance;
    return true;
  }
  const SceneBox& b = *best_box;
  const double c = b.cos_yaw, s = b.sin_yaw;
  Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
  // Room faces point inwards, object faces outwards.
  if (best_box == &room_) {
    n_local(best_axis) = best_neg ? 1.0 : -1.0;
  } else {
    n_local(best_axis) = best_neg ? -1.0 : 1.0;
  }
  hit.n_W = toWorld(c, s, n_local);
  const int face = 2 * best_axis + (n_local(best_axis) > 0.0 ? 1 : 0);
  hit.material = &b.faces[best_box == &room_ ? 2 * best_axis + (best_neg ? 0 : 1) : face];
  const Eigen::Vector3d pl = toLocal(c, s, hit.p_W - b.center) + b.half;
  faceCoords(best_axis, pl, hit.s_m, hit.t_m);
  return true;
}

double Scene::irradiance(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
  const float px = static_cast<float>(p.x()), py = static_cast<float>(p.y()), pz = static_cast<float>(p.z());
  const float nx = static_cast<float>(n.x()), ny = static_cast<float>(n.y()), nz = static_cast<float>(n.z());
  float e = static_cast<float>(ambient_);
  for (const LightGeom& l : light_geom_) {
    const float dx = l.x - px, dy = l.y - py, dz = l.z - pz;
    const float nd = nx * dx + ny * dy + nz * dz;
    if (nd <= 0.0f) continue;
    const float d2 = dx * dx + dy * dy + dz * dz;
    e += l.intensity * nd / (std::sqrt(d2) * (1.0f + d2 * l.inv_falloff2));
  }
  return e;
}

}  // namespace lmsckf::synth
