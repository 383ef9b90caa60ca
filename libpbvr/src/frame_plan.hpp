// pbvr: inputs of a frame, validated and reduced to plain values.
#pragma once

#include "backend.hpp"
#include "pbvr/camera.hpp"
#include "pbvr/render_settings.hpp"
#include "pbvr/scene.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr::detail {

/// The camera as the kernels see it, for a W*l x H*l subpixel buffer.
ProjectionView makeProjection(const Camera& camera, int widthSub, int heightSub);

/// Validates settings, camera and TF (InvalidArgumentError) and builds the plan.
/// The plan points to tf's table: tf must outlive it.
/// `camera` moved by -scene.origin(): in the frame of the scene's float points.
Camera cameraInSceneFrame(const Camera& camera, const Scene& scene);

/// `domain`: a part of a mesh (Renderer::renderKeys), whose V_grid and cap
/// are the whole mesh's; null for a scene rendered on its own.
FramePlan makeFramePlan(const Scene& scene, const TransferFunction& tf, const Camera& camera,
                        const RenderSettings& settings, const DomainTotals* domain = nullptr);

}  // namespace pbvr::detail
