// Embree scene construction, packet ray casting and shading.

#include <humanav/sim/materials.hpp>
#include <humanav/sim/renderer.hpp>
#include <humanav/sim/true_robot.hpp>

#include <embree3/rtcore.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace humanav::sim {

using Eigen::Matrix3f;
using Eigen::Vector2f;
using Eigen::Vector3f;
using geometry::Pose3;

namespace {

constexpr int kPacket = 16;                 // rays per rtcIntersect16 call: a 4 x 4 pixel tile
constexpr int kTile = 4;
constexpr float kMarkerBlack = 0.03f, kMarkerWhite = 0.85f;   // albedo of printed paper
constexpr float kMinFilterCosine = 0.2f;    // texture footprint stops growing beyond ~78 deg
const float kNaN = std::numeric_limits<float>::quiet_NaN();

/// Linear light in [0, 1] to 8-bit sRGB through a table (the renderer's last step per pixel).
class SrgbEncoder {
 public:
  SrgbEncoder() {
    for (int i = 0; i < kSize; ++i) {
      float c = static_cast<float>(i) / (kSize - 1);
      float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
      table_[i] = static_cast<uint8_t>(std::lround(255.0f * s));
    }
  }
  uint8_t operator()(float linear) const {
    int i = static_cast<int>(linear * (kSize - 1) + 0.5f);
    return table_[std::clamp(i, 0, kSize - 1)];
  }

 private:
  static constexpr int kSize = 4096;
  std::array<uint8_t, kSize> table_{};
};

/// What shading needs of one triangle, in one cache line (a hit then costs one memory access).
struct alignas(64) ShadingTriangle {
  Vector3f normal[3];                       // vertex normals in the instance's frame
  Vector2f uv[3];
  uint16_t label = 0;
  bool smooth = false;                      // else normal[0] is the face's normal
};

/// One Embree geometry inside an instanced scene.
struct Surface {
  std::vector<ShadingTriangle> triangles;   // by primID
  int texture = 0;                          // index into Impl::textures
  bool marker = false;                      // a checkerboard plate (analytic pattern)
};

/// One instance of the top-level scene: the static world, a scripted object or a robot link.
struct Instance {
  RTCScene scene = nullptr;
  RTCGeometry geometry = nullptr;
  std::vector<Surface> surfaces;            // by geomID inside `scene`
  Matrix3f rotation = Matrix3f::Identity(); // world_from_instance
  Vector3f translation = Vector3f::Zero();
  std::vector<int> decals;                  // instances of the marker plates mounted on this link
};

/// A resolved ray hit: everything shading needs.
struct SurfacePoint {
  const Surface* surface = nullptr;
  Vector3f normal;                          // world, unit, facing the ray
  Vector2f uv;
  float t = 0;                              // along the unit world ray
  float cosine = 1;                         // between ray and normal
  uint16_t label = 0;
  int instance = -1;
};

void throw_on_device_error(RTCDevice device, const char* what) {
  RTCError e = rtcGetDeviceError(device);
  if (e != RTC_ERROR_NONE) throw std::runtime_error(std::string("Embree error ") + std::to_string(e) + " while " + what);
}

RTCGeometry triangle_geometry(RTCDevice device, const TriangleMesh& mesh) {
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  for (size_t i = 0; i < mesh.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) vertices[3 * i + k] = mesh.positions[i][k];
  auto* indices = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
  rtcCommitGeometry(g);
  return g;
}

std::array<float, 12> column_major(const Matrix3f& R, const Vector3f& t) {
  return {R(0, 0), R(1, 0), R(2, 0), R(0, 1), R(1, 1), R(2, 1), R(0, 2), R(1, 2), R(2, 2), t.x(), t.y(), t.z()};
}

/// Camera rays: the same origin, per-pixel directions rotated into the world.
struct PerspectiveRays {
  const CameraRays& rays;
  Matrix3f rotation;
  Vector3f origin;
  Vector3f direction(int index) const { return rotation * Vector3f(rays.x[index], rays.y[index], rays.z[index]); }
  Vector3f origin_of(int) const { return origin; }
  float depth(int index, float t) const { return t * rays.z[index]; }
  float footprint(float t) const { return t * rays.pixel_angle; }
};

/// Parallel rays straight down (top view).
struct TopDownRays {
  Eigen::Vector2f min_xy;
  float step, height;
  int width, rows;
  Vector3f direction(int) const { return -Vector3f::UnitZ(); }
  Vector3f origin_of(int index) const {
    return {min_xy.x() + (index % width + 0.5f) * step, min_xy.y() + (rows - 1 - index / width + 0.5f) * step, height};
  }
  float depth(int, float t) const { return t; }
  float footprint(float) const { return step; }
};

}  // namespace

struct Renderer::Impl {
  Scene scene;
  RendererOptions options;
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<Instance> instances;          // by instance geomID in `top`
  std::vector<std::shared_ptr<const Texture>> textures;
  std::map<std::string, int> texture_of_material;
  std::vector<int> robot_link_instance;     // link index -> instance or -1
  std::vector<int> object_instance;         // object index -> instance or -1 (scripted objects)
  bool robot_visible = true, has_robot = false;
  bool dirty = true;
  Vector3f to_light;
  float ambient, diffuse;
  Vector3f background;
  SrgbEncoder srgb;

  Impl(const Scene& s, RendererOptions o) : scene(s), options(o) {
    // One build thread: the simulator runs the renderer on one core beside the walking engine.
    device = rtcNewDevice("threads=1");
    if (!device) throw std::runtime_error("cannot create an Embree device");
    top = rtcNewScene(device);
    rtcSetSceneFlags(top, RTC_SCENE_FLAG_DYNAMIC);
    rtcSetSceneBuildQuality(top, RTC_BUILD_QUALITY_LOW);
    to_light = (-scene.light.direction.normalized()).cast<float>();
    ambient = static_cast<float>(scene.light.ambient);
    diffuse = static_cast<float>(scene.light.intensity);
    background = scene.background.cast<float>();
    try {
      build_world();
    } catch (...) {   // e.g. an unreadable texture: the destructor will not run
      release();
      throw;
    }
  }

  ~Impl() { release(); }

  void release() {
    for (auto& in : instances) {
      if (in.geometry) rtcReleaseGeometry(in.geometry);
      if (in.scene) rtcReleaseScene(in.scene);
    }
    instances.clear();
    if (top) rtcReleaseScene(top);
    if (device) rtcReleaseDevice(device);
    top = nullptr;
    device = nullptr;
  }

  int texture_for(const std::string& material) {
    auto it = texture_of_material.find(material);
    if (it != texture_of_material.end()) return it->second;
    textures.push_back(Texture::baked(scene.material(material)));
    return texture_of_material[material] = static_cast<int>(textures.size()) - 1;
  }

  int constant_texture(const Eigen::Vector3d& color) {
    textures.push_back(std::make_shared<const Texture>(Texture::constant(color.cast<float>())));
    return static_cast<int>(textures.size()) - 1;
  }

  /// Adds a mesh to an instance's scene; labels = class of each triangle with `id`.
  void add_surface(Instance& in, TriangleMesh mesh, int texture, int id, bool marker = false) {
    if (mesh.triangles.empty()) return;
    RTCGeometry g = triangle_geometry(device, mesh);
    unsigned geom_id = rtcAttachGeometry(in.scene, g);
    rtcReleaseGeometry(g);
    Surface s;
    s.texture = texture;
    s.marker = marker;
    s.triangles.resize(mesh.triangles.size());
    for (size_t i = 0; i < mesh.triangles.size(); ++i) {
      ShadingTriangle& t = s.triangles[i];
      for (int k = 0; k < 3; ++k) {
        t.normal[k] = mesh.normals[mesh.triangles[i][k]];
        t.uv[k] = mesh.uvs[mesh.triangles[i][k]];
      }
      t.smooth = !(t.normal[0].isApprox(t.normal[1], 1e-6f) && t.normal[0].isApprox(t.normal[2], 1e-6f));
      t.label = make_label(mesh.classes[i], id);
    }
    if (in.surfaces.size() <= geom_id) in.surfaces.resize(geom_id + 1);
    in.surfaces[geom_id] = std::move(s);
  }

  int new_instance(bool high_quality) {
    Instance in;
    in.scene = rtcNewScene(device);
    rtcSetSceneBuildQuality(in.scene, high_quality ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM);
    instances.push_back(std::move(in));
    return static_cast<int>(instances.size()) - 1;
  }

  /// Commits an instance's scene and attaches it to the top-level scene under its index.
  void attach(int index) {
    Instance& in = instances[index];
    rtcCommitScene(in.scene);
    in.geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(in.geometry, in.scene);
    set_transform(in, Pose3::Identity());
    rtcAttachGeometryByID(top, in.geometry, static_cast<unsigned>(index));
    throw_on_device_error(device, "building the scene");
  }

  void set_transform(Instance& in, const Pose3& world_from_instance) {
    in.rotation = world_from_instance.linear().cast<float>();
    in.translation = world_from_instance.translation().cast<float>();
    auto m = column_major(in.rotation, in.translation);
    rtcSetGeometryTransform(in.geometry, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m.data());
    rtcCommitGeometry(in.geometry);
    dirty = true;
  }

  void build_world() {
    // Static objects are meshed in world coordinates into one BVH (textures continue across them);
    // scripted objects get their own instance so that moving them is a transform update.
    int world = new_instance(true);
    object_instance.assign(scene.objects.size(), -1);
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      const SceneObject& o = scene.objects[i];
      int texture = texture_for(o.material);
      // Image textures are pictures: each face shows the image from its corner.
      const TextureAnchor anchor = scene.material(o.material).kind == Material::Kind::image ? TextureAnchor::face : TextureAnchor::world;
      if (!o.motion) {
        add_surface(instances[world], object_mesh(o, o.pose, anchor), texture, o.id);
        continue;
      }
      int index = new_instance(false);
      add_surface(instances[index], object_mesh(o, Pose3::Identity(), anchor), texture, o.id);
      object_instance[i] = index;
    }
    attach(world);
    for (int index : object_instance)
      if (index >= 0) attach(index);
    place_objects(0.0);
  }

  void place_objects(double t) {
    for (size_t i = 0; i < object_instance.size(); ++i)
      if (object_instance[i] >= 0) set_transform(instances[object_instance[i]], scene.object_pose(scene.objects[i], t));
  }

  void build_robot(const robot::RobotModel& robot) {
    has_robot = true;
    robot_link_instance.assign(robot.links().size(), -1);
    std::vector<int> marker_links;
    for (const auto& joint_name : marker_mount_joints())
      if (auto j = robot.find_joint(joint_name)) marker_links.push_back(robot.joints()[*j].child_link);
    for (size_t l = 0; l < robot.links().size(); ++l) {
      const auto& link = robot.links()[l];
      bool is_marker = std::find(marker_links.begin(), marker_links.end(), static_cast<int>(l)) != marker_links.end();
      if (link.shapes.empty() && !is_marker) continue;
      int index = new_instance(false);
      const int id = static_cast<int>(l) + 1;
      for (const auto& shape : link.shapes) add_surface(instances[index], shape_mesh(shape), constant_texture(shape.color), id);
      if (is_marker) add_surface(instances[index], marker_plate_mesh(), 0, id, true);
      attach(index);
      robot_link_instance[l] = index;
    }
    for (int marker : marker_links) {
      int parent = robot.joints()[robot.links()[marker].parent_joint].parent_link;
      if (robot_link_instance[parent] >= 0) instances[robot_link_instance[parent]].decals.push_back(robot_link_instance[marker]);
    }
  }

  void commit() {
    if (!dirty) return;
    rtcCommitScene(top);
    throw_on_device_error(device, "updating the scene");
    dirty = false;
  }

  // ---- hit resolution and shading ----

  void resolve(const RTCRayHit16& rh, int lane, const Vector3f& dir, SurfacePoint& p) const {
    p.instance = static_cast<int>(rh.hit.instID[0][lane]);
    const Instance& in = instances[p.instance];
    const Surface& s = in.surfaces[rh.hit.geomID[lane]];
    const ShadingTriangle& tri = s.triangles[rh.hit.primID[lane]];
    const float u = rh.hit.u[lane], v = rh.hit.v[lane], w = 1.0f - u - v;
    p.surface = &s;
    p.normal = tri.smooth ? Vector3f((in.rotation * (w * tri.normal[0] + u * tri.normal[1] + v * tri.normal[2])).normalized())
                          : Vector3f(in.rotation * tri.normal[0]);
    p.uv = w * tri.uv[0] + u * tri.uv[1] + v * tri.uv[2];
    p.t = rh.ray.tfar[lane];
    p.label = tri.label;
    face_the_ray(p, dir);
  }

  static void face_the_ray(SurfacePoint& p, const Vector3f& dir) {
    p.cosine = -p.normal.dot(dir);
    if (p.cosine < 0) {   // meshes are seen from both sides (planes, the inside of a box)
      p.normal = -p.normal;
      p.cosine = -p.cosine;
    }
  }

  /// A hit on a link that carries a marker plate: the plate wins if it lies just behind the hit.
  void apply_decals(SurfacePoint& p, const Vector3f& origin, const Vector3f& dir) const {
    const Instance& in = instances[p.instance];
    if (in.decals.empty() || p.surface->marker) return;
    const Eigen::Vector2f half = (0.5 * MarkerBoard::plate_size()).cast<float>();
    for (int m : in.decals) {
      const Instance& plate = instances[m];
      const Vector3f o = plate.rotation.transpose() * (origin - plate.translation);
      const Vector3f d = plate.rotation.transpose() * dir;
      if (d.z() >= -1e-6f) continue;   // the plate faces +z; seen from behind it is hidden
      const float t = -o.z() / d.z();
      if (t < p.t || t > p.t + options.marker_decal_depth) continue;
      const Vector3f q = o + t * d;
      if (std::abs(q.x()) > half.x() || std::abs(q.y()) > half.y()) continue;
      const Surface& s = plate.surfaces.back();
      p.surface = &s;
      p.instance = m;
      p.normal = plate.rotation.col(2);
      p.uv = q.head<2>();
      p.t = t;
      p.label = s.triangles.front().label;
      face_the_ray(p, dir);
      return;
    }
  }

  /// Fraction of white on a plate over the pixel, from n x n sub-pixel rays against its plane.
  float marker_albedo(const SurfacePoint& p, const Vector3f& origin, const Vector3f& dir, const Vector3f& ddx,
                      const Vector3f& ddy) const {
    const int n = std::max(1, options.marker_supersampling);
    const Instance& plate = instances[p.instance];
    const Vector3f o = plate.rotation.transpose() * (origin - plate.translation);
    int white = 0;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const float sx = (i + 0.5f) / n - 0.5f, sy = (j + 0.5f) / n - 0.5f;
        const Vector3f d = plate.rotation.transpose() * (dir + sx * ddx + sy * ddy);
        const float t = std::abs(d.z()) > 1e-9f ? -o.z() / d.z() : 0.0f;
        const Vector3f q = o + t * d;
        white += !MarkerBoard::is_black(q.x(), q.y());
      }
    }
    return kMarkerBlack + (kMarkerWhite - kMarkerBlack) * white / static_cast<float>(n * n);
  }

  /// Lambert with ambient; `marker_gray` is the albedo of checkerboard plates (marker_albedo).
  Vector3f shade(const SurfacePoint& p, float footprint, float marker_gray, bool lit) const {
    const float filter = footprint / std::max(p.cosine, kMinFilterCosine);
    const Vector3f albedo =
        p.surface->marker ? Vector3f::Constant(marker_gray) : textures[p.surface->texture]->sample(p.uv.x(), p.uv.y(), filter);
    const float light = ambient + (lit ? diffuse * std::max(0.0f, p.normal.dot(to_light)) : 0.0f);
    return albedo * light;
  }

  // ---- the render loop ----

  /// The rays of one 4 x 4 pixel tile into a packet; pixels outside the image are invalid lanes.
  template <class Rays>
  static void load_tile(const Rays& rays, int tx, int ty, int width, int height, RTCRayHit16& rh, int* valid,
                        std::array<int, kPacket>& pixel) {
    for (int k = 0; k < kPacket; ++k) {
      const int x = tx + (k % kTile), y = ty + (k / kTile);
      const bool inside = x < width && y < height;
      valid[k] = inside ? -1 : 0;
      pixel[k] = inside ? y * width + x : 0;
      const Vector3f o = rays.origin_of(pixel[k]), d = rays.direction(pixel[k]);
      rh.ray.org_x[k] = o.x(), rh.ray.org_y[k] = o.y(), rh.ray.org_z[k] = o.z();
      rh.ray.dir_x[k] = d.x(), rh.ray.dir_y[k] = d.y(), rh.ray.dir_z[k] = d.z();
      rh.ray.tfar[k] = std::numeric_limits<float>::infinity();
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
  }

  static void allocate(int width, int height, unsigned channels, RenderImages& out) {
    if (channels & kColor) out.rgb.create(height, width, CV_8UC3);
    if (channels & kDepth) out.depth.create(height, width, CV_32FC1);
    if (channels & kLabels) out.labels.create(height, width, CV_16UC1);
    if (channels & kIncidence) out.incidence.create(height, width, CV_32FC1);
    if (channels & kNormals) out.normals.create(height, width, CV_32FC3);
  }

  /// Writes pixel i of every requested channel (p is only read when `hit`).
  template <class Rays>
  void write_pixel(const Rays& rays, int i, bool hit, const SurfacePoint& p, bool lit, int width, int height, unsigned channels,
                   RenderImages& out) const {
    if (channels & kDepth) out.depth.ptr<float>()[i] = hit ? rays.depth(i, p.t) : kNaN;
    if (channels & kLabels) out.labels.ptr<uint16_t>()[i] = hit ? p.label : 0;
    if (channels & kIncidence) out.incidence.ptr<float>()[i] = hit ? p.cosine : kNaN;
    if (channels & kNormals)
      out.normals.ptr<cv::Vec3f>()[i] = hit ? cv::Vec3f(p.normal.x(), p.normal.y(), p.normal.z()) : cv::Vec3f(kNaN, kNaN, kNaN);
    if (!(channels & kColor)) return;
    const Vector3f c = hit ? shade(p, rays.footprint(p.t), marker_gray(rays, i, p, width, height), lit) : background;
    uint8_t* rgb = out.rgb.ptr<uint8_t>() + 3 * static_cast<size_t>(i);
    rgb[0] = srgb(c.x()), rgb[1] = srgb(c.y()), rgb[2] = srgb(c.z());
  }

  template <class Rays>
  float marker_gray(const Rays& rays, int i, const SurfacePoint& p, int width, int height) const {
    if (!p.surface->marker) return 0.0f;
    return marker_albedo(p, rays.origin_of(i), rays.direction(i), pixel_step(rays, i, 1, width, height),
                         pixel_step(rays, i, width, width, height));
  }

  template <class Rays>
  void trace(const Rays& rays, int width, int height, unsigned channels, RenderImages& out) {
    commit();
    allocate(width, height, channels, out);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    alignas(64) RTCRayHit16 rh;
    alignas(64) int valid[kPacket];
    for (int k = 0; k < kPacket; ++k) {   // fields no ray of this renderer changes
      rh.ray.tnear[k] = 0.0f;
      rh.ray.time[k] = 0.0f;
      rh.ray.mask[k] = 0xFFFFFFFFu;
      rh.ray.id[k] = static_cast<unsigned>(k);
      rh.ray.flags[k] = 0;
    }
    std::array<int, kPacket> pixel{};
    std::array<SurfacePoint, kPacket> points;
    std::array<bool, kPacket> lit{};
    for (int ty = 0; ty < height; ty += kTile) {
      for (int tx = 0; tx < width; tx += kTile) {
        load_tile(rays, tx, ty, width, height, rh, valid, pixel);
        rtcIntersect16(valid, top, &context, &rh);
        for (int k = 0; k < kPacket; ++k) {
          if (!valid[k] || rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID) continue;
          const Vector3f dir(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]);
          resolve(rh, k, dir, points[k]);
          apply_decals(points[k], rays.origin_of(pixel[k]), dir);
        }
        if (channels & kColor) light_packet(rh, valid, points, lit, context);
        for (int k = 0; k < kPacket; ++k)
          if (valid[k]) write_pixel(rays, pixel[k], rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID, points[k], lit[k], width, height, channels, out);
      }
    }
  }

  /// Change of the ray direction to the next pixel along x (stride 1) or y (stride width).
  template <class Rays>
  static Vector3f pixel_step(const Rays& rays, int i, int stride, int width, int height) {
    const int n = width * height;
    const bool at_end = stride == 1 ? (i % width == width - 1) : (i + stride >= n);
    return at_end ? Vector3f(rays.direction(i) - rays.direction(i - stride)) : Vector3f(rays.direction(i + stride) - rays.direction(i));
  }

  /// Whether each hit sees the light: always without shadows, else one occlusion packet.
  void light_packet(const RTCRayHit16& rh, const int* valid, const std::array<SurfacePoint, kPacket>& points,
                    std::array<bool, kPacket>& lit, RTCIntersectContext& context) const {
    lit.fill(true);
    if (!options.shadows) return;
    alignas(64) RTCRay16 shadow;
    alignas(64) int shadow_valid[kPacket];
    for (int k = 0; k < kPacket; ++k) {
      const bool hit = valid[k] && rh.hit.geomID[k] != RTC_INVALID_GEOMETRY_ID && points[k].normal.dot(to_light) > 0;
      shadow_valid[k] = hit ? -1 : 0;
      if (!hit) continue;
      const float t = points[k].t;
      const Vector3f o = Vector3f(rh.ray.org_x[k], rh.ray.org_y[k], rh.ray.org_z[k]) +
                         t * Vector3f(rh.ray.dir_x[k], rh.ray.dir_y[k], rh.ray.dir_z[k]) + 1e-3f * points[k].normal;
      shadow.org_x[k] = o.x(), shadow.org_y[k] = o.y(), shadow.org_z[k] = o.z();
      shadow.dir_x[k] = to_light.x(), shadow.dir_y[k] = to_light.y(), shadow.dir_z[k] = to_light.z();
      shadow.tnear[k] = 0.0f;
      shadow.tfar[k] = std::numeric_limits<float>::infinity();
      shadow.time[k] = 0.0f;
      shadow.mask[k] = 0xFFFFFFFFu;
      shadow.id[k] = static_cast<unsigned>(k);
      shadow.flags[k] = 0;
    }
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    rtcOccluded16(shadow_valid, top, &context, &shadow);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (int k = 0; k < kPacket; ++k)
      if (shadow_valid[k]) lit[k] = shadow.tfar[k] >= 0;   // Embree sets tfar = -inf when occluded
  }
};

CameraRays CameraRays::of(const camera::CameraModel& camera) {
  CameraRays r;
  r.width = camera.width();
  r.height = camera.height();
  const size_t n = static_cast<size_t>(r.width) * r.height;
  r.x.resize(n), r.y.resize(n), r.z.resize(n);
  for (int v = 0; v < r.height; ++v) {
    for (int u = 0; u < r.width; ++u) {
      Eigen::Vector3d d = camera.unproject(Eigen::Vector2d(u, v));
      size_t i = static_cast<size_t>(v) * r.width + u;
      r.x[i] = static_cast<float>(d.x()), r.y[i] = static_cast<float>(d.y()), r.z[i] = static_cast<float>(d.z());
    }
  }
  r.pixel_angle = static_cast<float>(1.0 / std::max(camera.intrinsics().fx, camera.intrinsics().fy));
  return r;
}

Renderer::Renderer(const Scene& scene, RendererOptions options) : impl_(std::make_unique<Impl>(scene, options)) {}

Renderer::Renderer(const Scene& scene, const robot::RobotModel& robot, RendererOptions options)
    : impl_(std::make_unique<Impl>(scene, options)) {
  impl_->build_robot(robot);
  set_robot(std::vector<Pose3>(robot.links().size(), Pose3::Identity()));
}

Renderer::~Renderer() = default;

void Renderer::set_time(double t) { impl_->place_objects(t); }

void Renderer::set_robot(const std::vector<Pose3>& world_from_link) {
  if (!impl_->has_robot) throw std::logic_error("Renderer::set_robot: the renderer was built without a robot");
  if (world_from_link.size() != impl_->robot_link_instance.size())
    throw std::invalid_argument("Renderer::set_robot: " + std::to_string(world_from_link.size()) + " poses for " +
                                std::to_string(impl_->robot_link_instance.size()) + " links");
  for (size_t l = 0; l < world_from_link.size(); ++l) {
    int index = impl_->robot_link_instance[l];
    if (index >= 0) impl_->set_transform(impl_->instances[index], world_from_link[l]);
  }
}

void Renderer::set_robot_visible(bool visible) {
  if (visible == impl_->robot_visible) return;
  impl_->robot_visible = visible;
  for (int index : impl_->robot_link_instance) {
    if (index < 0) continue;
    if (visible) rtcEnableGeometry(impl_->instances[index].geometry);
    else rtcDisableGeometry(impl_->instances[index].geometry);
  }
  impl_->dirty = true;
}

void Renderer::render(const CameraRays& rays, const Pose3& world_from_optical, unsigned channels, RenderImages& out) {
  PerspectiveRays camera{rays, world_from_optical.linear().cast<float>(), world_from_optical.translation().cast<float>()};
  impl_->trace(camera, rays.width, rays.height, channels, out);
}

RenderImages Renderer::render(const CameraRays& rays, const Pose3& world_from_optical, unsigned channels) {
  RenderImages out;
  render(rays, world_from_optical, channels, out);
  return out;
}

RenderImages Renderer::render_top_view(const Eigen::Vector2d& min_xy, const Eigen::Vector2d& max_xy, double metres_per_pixel,
                                       double from_height, unsigned channels) {
  const int width = std::max(1, static_cast<int>(std::ceil((max_xy.x() - min_xy.x()) / metres_per_pixel)));
  const int height = std::max(1, static_cast<int>(std::ceil((max_xy.y() - min_xy.y()) / metres_per_pixel)));
  TopDownRays rays{min_xy.cast<float>(), static_cast<float>(metres_per_pixel), static_cast<float>(from_height), width, height};
  RenderImages out;
  impl_->trace(rays, width, height, channels, out);
  return out;
}

std::optional<RayHit> Renderer::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_distance) {
  impl_->commit();
  const double length = direction.norm();
  if (length <= 0) return std::nullopt;
  const Eigen::Vector3d d = direction / length;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x()), rh.ray.org_y = static_cast<float>(origin.y()), rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(d.x()), rh.ray.dir_y = static_cast<float>(d.y()), rh.ray.dir_z = static_cast<float>(d.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = static_cast<float>(std::min(max_distance, 1e30));
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  // Resolve through the packet path's code by copying the single hit into lane 0.
  alignas(64) RTCRayHit16 packet;
  packet.ray.tfar[0] = rh.ray.tfar;
  packet.hit.u[0] = rh.hit.u, packet.hit.v[0] = rh.hit.v;
  packet.hit.primID[0] = rh.hit.primID, packet.hit.geomID[0] = rh.hit.geomID, packet.hit.instID[0][0] = rh.hit.instID[0];
  SurfacePoint p;
  impl_->resolve(packet, 0, d.cast<float>(), p);
  return RayHit{p.t, p.label, p.normal.cast<double>()};
}

const Scene& Renderer::scene() const { return impl_->scene; }

}  // namespace humanav::sim
