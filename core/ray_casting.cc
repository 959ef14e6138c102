#include "core/ray_casting.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <embree3/rtcore.h>

#include "core/demonstration.h"
#include "core/error.h"
#include "core/geometry.h"

namespace pbd {
namespace {


struct Object {
  std::string name;
  TriangleMesh mesh;
  std::vector<Eigen::Vector3d> face_normals;  // O
  RTCScene scene = nullptr;                    // the mesh in O
  unsigned instance_id = 0;                    // its instance in the top-level scene
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  bool enabled = true;
};

struct QueryData {
  const Object* object;
  Eigen::Vector3d p_O;
  double best = 0;
  Eigen::Vector3d c_O = Eigen::Vector3d::Zero();
  int triangle = -1;
};

bool PointQueryCallback(RTCPointQueryFunctionArguments* args) {
  auto* data = static_cast<QueryData*>(args->userPtr);
  const TriangleMesh& m = data->object->mesh;
  const Eigen::Vector3i& t = m.triangles[args->primID];
  const Eigen::Vector3d c = CalcClosestPointOnTriangle(data->p_O, m.vertices[static_cast<size_t>(t[0])],
                                              m.vertices[static_cast<size_t>(t[1])], m.vertices[static_cast<size_t>(t[2])]);
  const double d = (c - data->p_O).norm();
  if (d < data->best) {
    data->best = d;
    data->c_O = c;
    data->triangle = static_cast<int>(args->primID);
    args->query->radius = static_cast<float>(d);
    return true;
  }
  return false;
}

void SetInstanceTransform(RTCGeometry instance, const Eigen::Isometry3d& X_WO) {
  float m[12];  // column-major 3×4
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 3; ++r) m[c * 3 + r] = static_cast<float>(X_WO.matrix()(r, c));
  }
  rtcSetGeometryTransform(instance, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m);
  rtcCommitGeometry(instance);
}

}  // namespace

struct RayCastScene::Impl {
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<Object> objects;
  std::vector<int> by_instance;  // instance geometry id -> object index

  Impl() {
    device = rtcNewDevice("threads=1");
    if (device == nullptr) throw InternalError("Embree: rtcNewDevice failed");
    top = rtcNewScene(device);
    rtcSetSceneFlags(top, RTC_SCENE_FLAG_ROBUST);
  }
  ~Impl() {
    for (Object& o : objects) rtcReleaseScene(o.scene);
    rtcReleaseScene(top);
    rtcReleaseDevice(device);
  }
  const Object& At(int i, const char* what) const {
    if (i < 0 || i >= static_cast<int>(objects.size())) {
      throw InputError(std::string("ray-cast scene: ") + what + ": object index " + std::to_string(i) +
                       " out of range [0, " + std::to_string(objects.size()) + ")");
    }
    return objects[static_cast<size_t>(i)];
  }
};

RayCastScene::RayCastScene() : impl_(std::make_unique<Impl>()) { rtcCommitScene(impl_->top); }
RayCastScene::~RayCastScene() = default;
RayCastScene::RayCastScene(RayCastScene&&) noexcept = default;
RayCastScene& RayCastScene::operator=(RayCastScene&&) noexcept = default;

int RayCastScene::AddObject(const TriangleMesh& mesh, const Eigen::Isometry3d& X_WO, const std::string& name) {
  ValidateMesh(mesh, name);
  if (!IsFiniteRigid(X_WO)) throw InputError(name + ": pose: expected a finite rigid transform");
  Object o;
  o.name = name;
  o.mesh = mesh;
  o.X_WO = X_WO;
  o.face_normals.reserve(mesh.triangles.size());
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) o.face_normals.push_back(CalcTriangleNormal(mesh, t));

  o.scene = rtcNewScene(impl_->device);
  rtcSetSceneBuildQuality(o.scene, RTC_BUILD_QUALITY_HIGH);
  rtcSetSceneFlags(o.scene, RTC_SCENE_FLAG_ROBUST);  // watertight: no ray slips between two triangles
  RTCGeometry g = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) v[3 * i + static_cast<size_t>(k)] = static_cast<float>(mesh.vertices[i][k]);
  }
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(unsigned), mesh.triangles.size()));
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) idx[3 * i + static_cast<size_t>(k)] = static_cast<unsigned>(mesh.triangles[i][k]);
  }
  rtcCommitGeometry(g);
  rtcAttachGeometry(o.scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(o.scene);

  RTCGeometry inst = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, o.scene);
  SetInstanceTransform(inst, X_WO);
  o.instance_id = rtcAttachGeometry(impl_->top, inst);
  rtcReleaseGeometry(inst);
  rtcCommitScene(impl_->top);
  const int index = static_cast<int>(impl_->objects.size());
  if (impl_->by_instance.size() <= o.instance_id) impl_->by_instance.resize(o.instance_id + 1, -1);
  impl_->by_instance[o.instance_id] = index;
  impl_->objects.push_back(std::move(o));
  return index;
}

int RayCastScene::num_objects() const { return static_cast<int>(impl_->objects.size()); }
const std::string& RayCastScene::name(int object) const { return impl_->At(object, "name").name; }
const TriangleMesh& RayCastScene::mesh(int object) const { return impl_->At(object, "mesh").mesh; }
const Eigen::Isometry3d& RayCastScene::pose(int object) const { return impl_->At(object, "pose").X_WO; }
bool RayCastScene::enabled(int object) const { return impl_->At(object, "enabled").enabled; }

void RayCastScene::SetPose(int object, const Eigen::Isometry3d& X_WO) {
  const Object& o = impl_->At(object, "SetPose");
  if (!IsFiniteRigid(X_WO)) throw InputError(o.name + ": pose: expected a finite rigid transform");
  Object& m = impl_->objects[static_cast<size_t>(object)];
  m.X_WO = X_WO;
  SetInstanceTransform(rtcGetGeometry(impl_->top, m.instance_id), X_WO);
  rtcCommitScene(impl_->top);
}

void RayCastScene::SetEnabled(int object, bool enabled) {
  impl_->At(object, "SetEnabled");
  Object& m = impl_->objects[static_cast<size_t>(object)];
  if (m.enabled == enabled) return;
  m.enabled = enabled;
  RTCGeometry inst = rtcGetGeometry(impl_->top, m.instance_id);
  if (enabled) {
    rtcEnableGeometry(inst);
  } else {
    rtcDisableGeometry(inst);
  }
  rtcCommitScene(impl_->top);
}

RayHit RayCastScene::CastRay(const Eigen::Vector3d& p_W, const Eigen::Vector3d& d_W, double t_max) const {
  RayHit out;
  const double len = d_W.norm();
  if (!(len > 0) || !p_W.allFinite()) return out;
  RayQuery q;
  q.origin_W = p_W.cast<float>();
  q.direction_W = (d_W / len).cast<float>();
  q.t_max = static_cast<float>(std::min(t_max, 1e30));
  std::vector<RayBatchHit> hits;
  CastRays({q}, &hits);
  if (hits[0].object < 0) return out;
  out.distance = hits[0].distance;
  out.object = hits[0].object;
  out.triangle = hits[0].triangle;
  const Object& o = impl_->objects[static_cast<size_t>(out.object)];
  out.n_W = o.X_WO.linear() * o.face_normals[static_cast<size_t>(out.triangle)];
  return out;
}

void RayCastScene::CastRays(const std::vector<RayQuery>& rays, std::vector<RayBatchHit>* hits) const {
  hits->assign(rays.size(), RayBatchHit{});
  // Packets of 16 consecutive rays (neighbouring pixels are coherent): Embree's SIMD packet path.
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (size_t start = 0; start < rays.size(); start += 16) {
    const size_t n = std::min<size_t>(16, rays.size() - start);
    for (size_t i = 0; i < 16; ++i) {
      const RayQuery& q = rays[start + std::min(i, n - 1)];
      valid[i] = i < n ? -1 : 0;
      rh.ray.org_x[i] = q.origin_W.x();
      rh.ray.org_y[i] = q.origin_W.y();
      rh.ray.org_z[i] = q.origin_W.z();
      rh.ray.dir_x[i] = q.direction_W.x();
      rh.ray.dir_y[i] = q.direction_W.y();
      rh.ray.dir_z[i] = q.direction_W.z();
      rh.ray.tnear[i] = 0;
      rh.ray.tfar[i] = q.t_max;
      rh.ray.time[i] = 0;
      rh.ray.mask[i] = 0xFFFFFFFFu;
      rh.ray.id[i] = static_cast<unsigned>(i);
      rh.ray.flags[i] = 0;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, impl_->top, &context, &rh);
    for (size_t i = 0; i < n; ++i) {
      if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      const unsigned inst = rh.hit.instID[0][i];
      if (inst == RTC_INVALID_GEOMETRY_ID || inst >= impl_->by_instance.size()) continue;
      RayBatchHit& h = (*hits)[start + i];
      h.distance = rh.ray.tfar[i];
      h.object = impl_->by_instance[inst];
      h.triangle = static_cast<int>(rh.hit.primID[i]);
      const Object& o = impl_->objects[static_cast<size_t>(h.object)];
      const Eigen::Vector3d n_W = o.X_WO.linear() * o.face_normals[rh.hit.primID[i]];
      h.cos_incidence = static_cast<float>(n_W.dot(rays[start + i].direction_W.cast<double>()));
    }
  }
}

void RayCastScene::CastOcclusionRays(const std::vector<RayQuery>& rays, std::vector<char>* occluded) const {
  occluded->assign(rays.size(), 0);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
  alignas(64) RTCRay16 ray;
  alignas(64) int valid[16];
  for (size_t start = 0; start < rays.size(); start += 16) {
    const size_t n = std::min<size_t>(16, rays.size() - start);
    for (size_t i = 0; i < 16; ++i) {
      const RayQuery& q = rays[start + std::min(i, n - 1)];
      valid[i] = i < n ? -1 : 0;
      ray.org_x[i] = q.origin_W.x();
      ray.org_y[i] = q.origin_W.y();
      ray.org_z[i] = q.origin_W.z();
      ray.dir_x[i] = q.direction_W.x();
      ray.dir_y[i] = q.direction_W.y();
      ray.dir_z[i] = q.direction_W.z();
      ray.tnear[i] = 0;
      ray.tfar[i] = q.t_max;
      ray.time[i] = 0;
      ray.mask[i] = 0xFFFFFFFFu;
      ray.id[i] = static_cast<unsigned>(i);
      ray.flags[i] = 0;
    }
    rtcOccluded16(valid, impl_->top, &context, &ray);
    // Embree sets tfar to -inf for an occluded ray.
    for (size_t i = 0; i < n; ++i) (*occluded)[start + i] = ray.tfar[i] < 0 ? 1 : 0;
  }
}

ClosestPoint RayCastScene::FindClosestPoint(int object, const Eigen::Vector3d& p_W, double max_distance) const {
  const Object& o = impl_->At(object, "FindClosestPoint");
  ClosestPoint out;
  if (!p_W.allFinite()) return out;
  QueryData data{&o, o.X_WO.inverse() * p_W, std::isfinite(max_distance) ? max_distance : 1e30};
  RTCPointQuery query;
  query.x = static_cast<float>(data.p_O.x());
  query.y = static_cast<float>(data.p_O.y());
  query.z = static_cast<float>(data.p_O.z());
  query.time = 0;
  query.radius = static_cast<float>(std::min(data.best, 1e30));
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(o.scene, &query, &context, PointQueryCallback, &data);
  if (data.triangle < 0) return out;
  out.distance = data.best;
  out.triangle = data.triangle;
  out.p_W = o.X_WO * data.c_O;
  out.n_W = o.X_WO.linear() * o.face_normals[static_cast<size_t>(data.triangle)];
  return out;
}

bool RayCastScene::IsInside(int object, const Eigen::Vector3d& p_W) const {
  const Object& o = impl_->At(object, "IsInside");
  const Eigen::Vector3d p_O = o.X_WO.inverse() * p_W;
  const Eigen::Vector3f dir = Eigen::Vector3f(0.0123f, 0.0371f, 1.0f).normalized();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  int crossings = 0;
  float tnear = 0;
  for (int guard = 0; guard < 10000; ++guard) {
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(p_O.x());
    rh.ray.org_y = static_cast<float>(p_O.y());
    rh.ray.org_z = static_cast<float>(p_O.z());
    rh.ray.dir_x = dir.x();
    rh.ray.dir_y = dir.y();
    rh.ray.dir_z = dir.z();
    rh.ray.tnear = tnear;
    rh.ray.tfar = 1e30f;
    rh.ray.time = 0;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(o.scene, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
    ++crossings;
    tnear = rh.ray.tfar + 1e-6f * std::max(1.0f, rh.ray.tfar);
  }
  return crossings % 2 == 1;
}

}  // namespace pbd
