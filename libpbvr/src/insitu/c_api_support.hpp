// pbvr: what the C APIs (pbvr/pbvr.h, and pbvr/pbvr_mpi.h over MPI ranks)
// share: handles in a registry, errors mapped to a status and a message, and
// the checks that turn C arguments into the library's views.
//
// Handles are numbers from a counter that never repeats, looked up in a
// registry: a destroyed or made-up handle is found missing, never
// dereferenced. Every entry point catches everything: no exception crosses
// into C or Fortran.
#pragma once

#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "pbvr/camera.hpp"
#include "pbvr/error.hpp"
#include "pbvr/mesh.hpp"
#include "pbvr/pbvr.h"
#include "pbvr/render_settings.hpp"
#include "pbvr/transfer_function.hpp"

namespace pbvr::capi {

inline void require(bool condition, const std::string& what) {
  if (!condition) throw InvalidArgumentError(what);
}

/// Maps the library's errors (and anything else) to a status and a message.
template <typename Work>
pbvr_status guarded(std::string& message, Work&& work) {
  try {
    work();
    message.clear();
    return PBVR_STATUS_OK;
  } catch (const InvalidMeshError& e) {
    message = e.what();
    return PBVR_STATUS_INVALID_MESH;
  } catch (const InvalidArgumentError& e) {
    message = e.what();
    return PBVR_STATUS_INVALID_ARGUMENT;
  } catch (const BackendUnavailableError& e) {
    message = e.what();
    return PBVR_STATUS_BACKEND_UNAVAILABLE;
  } catch (const OutOfMemoryError& e) {
    message = e.what();
    return PBVR_STATUS_OUT_OF_MEMORY;
  } catch (const FileError& e) {
    message = e.what();
    return PBVR_STATUS_FILE_ERROR;
  } catch (const UnsupportedError& e) {
    message = e.what();
    return PBVR_STATUS_UNSUPPORTED;
  } catch (const CudaError& e) {
    message = e.what();
    return PBVR_STATUS_BACKEND_ERROR;
  } catch (const std::bad_alloc&) {
    message = "out of host memory";
    return PBVR_STATUS_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    message = std::string("internal error: ") + e.what();
    return PBVR_STATUS_INTERNAL_ERROR;
  } catch (...) {
    message = "internal error: an unknown exception";
    return PBVR_STATUS_INTERNAL_ERROR;
  }
}

/// The live contexts of one C API, by handle.
template <typename Context>
class Registry {
 public:
  struct Box {
    std::unique_ptr<Context> context;
    std::string message;
  };

  std::uint64_t add(std::unique_ptr<Context> context) {
    auto box = std::make_shared<Box>();
    box->context = std::move(context);
    std::lock_guard<std::mutex> lock(mutex_);
    const std::uint64_t handle = next_++;
    boxes_.emplace(handle, std::move(box));
    return handle;
  }
  std::shared_ptr<Box> find(std::uint64_t handle) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = boxes_.find(handle);
    return it == boxes_.end() ? nullptr : it->second;
  }
  /// Takes the context out (it goes with the last reference), or null.
  std::shared_ptr<Box> remove(std::uint64_t handle) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = boxes_.find(handle);
    if (it == boxes_.end()) return nullptr;
    std::shared_ptr<Box> box = std::move(it->second);
    boxes_.erase(it);
    return box;
  }
  /// Messages about calls whose handle is not a live context (this thread's).
  static std::string& handleMessage() {
    thread_local std::string message;
    return message;
  }
  static std::string missing(const char* function, std::uint64_t handle) {
    return std::string(function) + ": context " + std::to_string(handle) +
           " is not a live context (never created, or destroyed)";
  }
  /// The context's last message, or the handle message: a thread-local copy,
  /// since the box may die once the lock is gone.
  const char* message(std::uint64_t handle) {
    const std::shared_ptr<Box> box = find(handle);
    thread_local std::string copy;
    copy = box ? box->message : handleMessage();
    return copy.c_str();
  }
  /// Runs work(context) on a live context, recording its message there.
  template <typename Work>
  pbvr_status on(std::uint64_t handle, const char* function, Work&& work) {
    const std::shared_ptr<Box> box = find(handle);
    if (!box) {
      handleMessage() = missing(function, handle);
      return PBVR_STATUS_INVALID_HANDLE;
    }
    const pbvr_status status = guarded(box->message, [&] { work(*box->context); });
    if (status != PBVR_STATUS_OK) box->message = std::string(function) + ": " + box->message;
    return status;
  }

 private:
  std::mutex mutex_;
  std::unordered_map<std::uint64_t, std::shared_ptr<Box>> boxes_;
  std::uint64_t next_ = 1;
};

inline ArrayView arrayOf(const pbvr_array* array, const char* name, bool indices) {
  require(array != nullptr, std::string(name) + " is a null pointer");
  if (indices)
    require(array->type == PBVR_TYPE_INT32 || array->type == PBVR_TYPE_INT64,
            std::string(name) + ": the type must be PBVR_TYPE_INT32 or PBVR_TYPE_INT64");
  else
    require(array->type == PBVR_TYPE_FLOAT32 || array->type == PBVR_TYPE_FLOAT64,
            std::string(name) + ": the type must be PBVR_TYPE_FLOAT32 or PBVR_TYPE_FLOAT64");
  require(array->count >= 0, std::string(name) + ": negative count");
  require(array->stride_bytes >= 0, std::string(name) + ": negative stride");
  require(array->count == 0 || array->data != nullptr, std::string(name) + ": null data");
  static constexpr ValueType kTypes[] = {ValueType::Float32, ValueType::Float64, ValueType::Int32,
                                         ValueType::Int64};
  const ValueType type = kTypes[array->type];
  require(array->stride_bytes == 0 || array->stride_bytes >= valueTypeSize(type),
          std::string(name) + ": the stride is smaller than an element");
  return {array->data, type, array->count, array->stride_bytes};
}

inline std::string nameOf(const char* name) {
  require(name != nullptr, "the field name is a null pointer");
  return name;
}

/// pbvr_share_mesh's arguments as views, checked against each other.
inline std::pair<PointsView, TetsView> meshOf(const pbvr_array* x, const pbvr_array* y,
                                              const pbvr_array* z, const pbvr_array* tets,
                                              int64_t cellCount) {
  const ArrayView vx = arrayOf(x, "x", false), vy = arrayOf(y, "y", false),
                  vz = arrayOf(z, "z", false), vt = arrayOf(tets, "tets", true);
  require(vy.count == vx.count && vz.count == vx.count,
          "x, y and z have " + std::to_string(vx.count) + ", " + std::to_string(vy.count) +
              " and " + std::to_string(vz.count) + " values; they must be equal");
  require(cellCount > 0, "cell_count " + std::to_string(cellCount) + " must be positive");
  require(vt.count == 4 * cellCount,
          "tets has " + std::to_string(vt.count) +
              " indices, expected 4 * cell_count = " + std::to_string(4 * cellCount));
  require(vt.strideBytes == 0 || vt.strideBytes == valueTypeSize(vt.type),
          "tets must be packed (stride 0 or the element size)");
  return {{vx, vy, vz}, {vt.data, vt.type, cellCount}};
}

/// pbvr_set_particle_budget's count, checked and rounded.
inline std::uint64_t particleBudgetOf(double particles) {
  require(std::isfinite(particles) && particles >= 0.0 &&
              particles <= static_cast<double>(RenderSettings::kMaxParticleBudget),
          "particles " + std::to_string(particles) + " is not in [0, 2^40]");
  return static_cast<std::uint64_t>(std::llround(particles));
}

/// pbvr_set_camera's look-at camera.
inline Camera cameraOf(const double eye[3], const double target[3], const double up[3],
                       double fovYDegrees) {
  require(eye != nullptr && target != nullptr && up != nullptr,
          "eye, target and up must not be null");
  Camera camera;
  camera.eye = {eye[0], eye[1], eye[2]};
  camera.target = {target[0], target[1], target[2]};
  camera.up = {up[0], up[1], up[2]};
  camera.fovYDegrees = fovYDegrees;
  return camera;
}

/// pbvr_set_transfer_function's table; `fieldRange` is set when min == max
/// (the table then spans the field's range of each frame).
inline TransferFunction transferFunctionOf(const float* rgba, int32_t entries, float rangeMin,
                                           float rangeMax, bool& fieldRange) {
  require(rgba != nullptr, "rgba is a null pointer");
  require(entries >= 2 && entries <= 65536,
          "entries " + std::to_string(entries) + " is not in 2..65536");
  std::vector<Rgba> table(static_cast<std::size_t>(entries));
  for (std::size_t i = 0; i < table.size(); ++i)
    table[i] = {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]};
  fieldRange = rangeMin == rangeMax;
  return TransferFunction(std::move(table), fieldRange ? 0.0f : rangeMin,
                          fieldRange ? 1.0f : rangeMax);
}

}  // namespace pbvr::capi
