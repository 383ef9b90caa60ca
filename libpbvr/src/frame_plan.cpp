#include "frame_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <string>

#include "pbvr/error.hpp"
#include "vec3.hpp"

namespace pbvr::detail {
namespace {

void store(float out[3], const Vec3& v) {
  for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(v[k]);
}

ClassificationMode classificationMode(Classification classification) {
  switch (classification) {
    case Classification::Pre:
      return kPre;
    case Classification::Pixel:
      return kPixel;
    case Classification::Post:
      break;
  }
  return kPost;
}

}  // namespace

ProjectionView makeProjection(const Camera& camera, int widthSub, int heightSub) {
  ProjectionView view{};
  const Vec3 forward = normalized(sub(camera.target, camera.eye));
  const Vec3 right = normalized(cross(forward, camera.up));
  const Vec3 up = cross(right, forward);
  store(view.eye, camera.eye);
  store(view.forward, forward);
  store(view.right, right);
  store(view.up, up);
  view.nearPlane = static_cast<float>(camera.nearPlane);
  view.farPlane = static_cast<float>(camera.farPlane);
  view.orthographic = camera.projection == Projection::Orthographic ? 1 : 0;
  view.focal = view.orthographic
                   ? static_cast<float>(heightSub / camera.orthoHeight)
                   : static_cast<float>(0.5 * heightSub /
                                        std::tan(camera.fovYDegrees * std::numbers::pi / 360.0));
  view.centerX = 0.5f * static_cast<float>(widthSub);
  view.centerY = 0.5f * static_cast<float>(heightSub);
  view.windowX = 0.0f;
  view.windowY = 0.0f;
  view.widthSub = widthSub;
  view.heightSub = heightSub;
  return view;
}

Camera cameraInSceneFrame(const Camera& camera, const Scene& scene) {
  Camera moved = camera;
  for (int k = 0; k < 3; ++k) {
    moved.eye[k] -= scene.origin()[k];
    moved.target[k] -= scene.origin()[k];
  }
  return moved;
}

FramePlan makeFramePlan(const Scene& scene, const TransferFunction& tf, const Camera& worldCamera,
                        const RenderSettings& settings, const DomainTotals* domain) {
  settings.validate();
  worldCamera.validate();
  // The scene's float points are relative to its origin: so is the camera.
  const Camera camera = cameraInSceneFrame(worldCamera, scene);
  if (scene.scalar().empty())
    throw InvalidArgumentError("the scene has no field to render (a mesh without fields)");
  const float tfMin = tf.rangeMin(), tfMax = tf.rangeMax();
  if (!(std::isfinite(tfMin) && std::isfinite(tfMax) && tfMin < tfMax))
    throw InvalidArgumentError("transfer function range must be finite with min < max");
  if (tf.table().size() < 2) throw InvalidArgumentError("transfer function needs 2 entries");
  // The kernels step through the table at (size - 1) / (max - min) entries per
  // unit, in float: a range so narrow that this overflows is refused (found
  // by fuzzing the in-situ API with a nearly constant field).
  const double entriesPerUnit = static_cast<double>(tf.table().size() - 1) /
                                (static_cast<double>(tfMax) - static_cast<double>(tfMin));
  if (!(entriesPerUnit <= std::numeric_limits<float>::max()))
    throw InvalidArgumentError("transfer function range [" + std::to_string(tfMin) + ", " +
                               std::to_string(tfMax) + "] is too narrow for float arithmetic");

  FramePlan plan;
  const PixelRect rect = settings.renderedRect();
  plan.width = rect.width;
  plan.height = rect.height;
  plan.level = settings.subpixelLevel;
  plan.seed = settings.seed;
  plan.classification = classificationMode(settings.classification);
  plan.threads = settings.threads;
  plan.gaussian = settings.gaussian;
  plan.stageTimes = settings.stageTimes;
  plan.tfTable = &tf.table();
  plan.particleBudget = settings.particleBudget;
  double totalVolume = scene.totalVolume();
  if (domain != nullptr) {
    if (!(std::isfinite(domain->totalVolume) && domain->totalVolume > 0.0))
      throw InvalidArgumentError("the whole mesh's total volume must be finite and > 0, not " +
                                 std::to_string(domain->totalVolume));
    totalVolume = domain->totalVolume;
    plan.domainCandidates = true;
    plan.domainCandidateSum = {domain->expectedCandidates.hi, domain->expectedCandidates.lo};
  }
  if (settings.density == DensityModel::OpacityCorrect) {
    plan.density = kOpacityDensity;
    auto clamped = std::make_shared<std::vector<Rgba>>(tf.table());
    for (Rgba& entry : *clamped) entry.a = std::min(entry.a, kMaxCorrectOpacity);
    plan.ownTable = clamped;
    plan.tfTable = clamped.get();
  }
  plan.tfRangeMin = tfMin;
  plan.tfRangeMax = tfMax;
  const int level = settings.subpixelLevel;
  plan.projection = makeProjection(camera, settings.width * level, settings.height * level);
  // The region's window (exact: the subpixel counts are below 2^24).
  plan.projection.windowX = static_cast<float>(rect.x * level);
  plan.projection.windowY = static_cast<float>(rect.y * level);
  plan.projection.widthSub = rect.width * level;
  plan.projection.heightSub = rect.height * level;

  const double focal = plan.projection.focal;
  plan.candidatesPerBoundVolume = plan.density == kOpacityDensity
                                      ? focal * focal / settings.unitDistance
                                      : static_cast<double>(settings.particleBudget) / totalVolume;

  SuperimposeView& s = plan.superimpose;
  s.width = rect.width;
  s.height = rect.height;
  s.level = settings.subpixelLevel;
  s.background = settings.background;
  s.classification = plan.classification;
  s.depthEnhancement = settings.depthEnhancement ? 1 : 0;
  s.depthStrength = settings.depthStrength;
  const Vec3 forward = normalized(sub(camera.target, camera.eye));
  // The whole mesh's bounds (a part of it spans the same depth range).
  const Bounds& bounds = scene.domainBounds();
  const double centerDepth = dot(sub(bounds.center(), worldCamera.eye), forward);
  const double radius = bounds.radius() > 0.0 ? bounds.radius() : 1.0;
  s.depthNear = static_cast<float>(centerDepth - radius);
  s.depthInvRange = static_cast<float>(1.0 / (2.0 * radius));

  return plan;
}

}  // namespace pbvr::detail
