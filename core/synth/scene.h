#pragma once
// The synthetic world: a closed room (axis-aligned box seen from inside)
// enclosing the trajectory, textured boxes standing in it (crates, cabinets,
// pillars, posters on the walls) that keep a clearance from the trajectory,
// point lights under the ceiling, and optional marker spheres (tests).
// Ray casting is exact (slab tests); there are no shadows.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lmsckf::synth {

/// How one face of a box is textured.
struct SurfaceMaterial {
  int texture = 0;                        ///< index into the TextureBank
  double scale_m = 2.0;                   ///< metres covered by one texture width
  double offset_u = 0.0, offset_v = 0.0;  ///< texture offset, in texture widths
  float gain = 1.0f;                      ///< reflectance = bias + gain * texture
  float bias = 0.0f;
};

/// A box rotated by `yaw` about world z (the room, an object or a poster); lengths in m.
struct SceneBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< in W
  Eigen::Vector3d half = Eigen::Vector3d::Ones();    ///< half extents (local axes)
  double yaw = 0.0;                                  ///< rotation about world z, rad
  SurfaceMaterial faces[6];                          ///< -x, +x, -y, +y, -z, +z (local)
  /// Distance from a world point to the box (0 inside).
  double distance(const Eigen::Vector3d& p_W) const;
  /// Caches cos/sin(yaw) and the bounding radius; call after changing the box.
  void finalize();
  double cos_yaw = 1.0, sin_yaw = 0.0, radius = 1.0;  ///< set by finalize(); radius of the bounding sphere, m
};

/// A uniform sphere (tests: a known point to track).
struct MarkerSphere {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  ///< m
  double radius_m = 0.05;
  float reflectance = 1.0f;  ///< [0, 1]
};

/// A light under the ceiling.
struct PointLight {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< m
  double intensity = 1.0;                         ///< relative irradiance at distance 0
  double falloff_m = 2.5;                         ///< irradiance ~ 1 / (1 + (d / falloff)^2)
};

/// The nearest surface a ray hits.
struct SceneHit {
  double t = 0.0;                                  ///< ray parameter (metres for a unit direction)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< hit point, m
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< unit surface normal
  const SurfaceMaterial* material = nullptr;  ///< points into the Scene (valid while it lives); nullptr for a marker
  double s_m = 0.0, t_m = 0.0;                ///< in-surface coordinates (metres)
  float marker_reflectance = 0.0f;            ///< markers only
};

/// How Scene::build lays out the room (YAML map `scene`).
struct SceneConfig {
  double wall_margin_m = 1.5;     ///< trajectory bounding box -> walls
  double floor_margin_m = 0.8;    ///< below the lowest trajectory point
  double ceiling_margin_m = 1.2;  ///< above the highest
  double min_room_size_m = 6.0;   ///< horizontal, each axis
  int objects = 16;               ///< boxes to place (crates, cabinets, pillars)
  int posters = 8;                ///< thin textured panels on the walls
  double clearance_m = 0.6;       ///< minimum distance of any object to the trajectory
  double ambient = 0.35;          ///< irradiance without point lights
  double light_spacing_m = 3.0;   ///< ceiling light grid
};

/// The room, its objects, lights and markers; a plain value. The const calls only read (thread-safe).
class Scene {
 public:
  /// Builds a room around the sampled path (world positions of the body, m); deterministic per `seed`; materials
  /// use texture indices below `texture_count`.
  static Scene build(const std::vector<Eigen::Vector3d>& path_W, const SceneConfig& cfg, int texture_count,
                     uint64_t seed);

  /// Nearest hit along o + t d (d unit), t > 1e-6. False if nothing is hit.
  /// `candidates` (optional) restricts the objects searched to those indices
  /// (frustum culling by the renderer); markers and the room are always searched.
  bool intersect(const Eigen::Vector3d& o_W, const Eigen::Vector3d& d_W, SceneHit& hit,
                 const std::vector<int>* candidates = nullptr) const;
  /// Indices of the objects whose bounding sphere touches the view frustum of
  /// a camera at T_W_C whose rays span x/z in [x_lo, x_hi], y/z in [y_lo, y_hi].
  std::vector<int> objectsInFrustum(const Eigen::Matrix3d& R_W_C, const Eigen::Vector3d& p_W_C, double x_lo,
                                    double x_hi, double y_lo, double y_hi) const;
  /// Irradiance (relative units) arriving at a surface point with normal n.
  double irradiance(const Eigen::Vector3d& p_W, const Eigen::Vector3d& n_W) const;

  /// Adds a marker sphere (not thread-safe with renders in flight).
  void addMarker(const MarkerSphere& m) { markers_.push_back(m); }
  void clearMarkers() { markers_.clear(); }
  const SceneBox& room() const { return room_; }
  const std::vector<SceneBox>& objects() const { return objects_; }
  const std::vector<PointLight>& lights() const { return lights_; }
  /// Smallest distance between the path used to build the scene and any object.
  double minClearance(const std::vector<Eigen::Vector3d>& path_W) const;

 private:
  /// Compact single-precision copies for the per-pixel search (cache-friendly).
  struct BoxGeom {
    float cx, cy, cz, r, r2, c, s, hx, hy, hz;
  };
  struct LightGeom {
    float x, y, z, intensity, inv_falloff2;
  };
  void finalizeGeometry();
  SceneBox room_;
  std::vector<SceneBox> objects_;
  std::vector<BoxGeom> geom_;
  std::vector<LightGeom> light_geom_;
  std::vector<MarkerSphere> markers_;
  std::vector<PointLight> lights_;
  double ambient_ = 0.35;
};

}  // namespace lmsckf::synth
