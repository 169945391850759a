// Tests of the thin Vulkan layer (src/vk/vk_*): device report, buffers, the 2D split of large
// dispatches, and the errors for too-large buffers and bindings. Validation layers on.
#include <catch2/catch.hpp>

#include <numeric>

#include "core/error.hpp"
#include "shaders/test_registry.hpp"
#include "test_gpu_context.hpp"
#include "vk/vk_buffer.hpp"
#include "vk/vk_check.hpp"
#include "vk/vk_pipeline.hpp"

using namespace aiw;

namespace {
struct IotaPush {
  uint32_t count, mul, add;
};
}  // namespace

TEST_CASE("gpu layer: the device reports the limits the kernels rely on", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const DeviceInfo& info = ctx->info();
  INFO(info.summary());
  CHECK(!info.name.empty());
  CHECK(info.max_storage_buffer_range >= (uint64_t(1) << 27) - 1);
  CHECK(info.max_workgroup_count[0] >= 65535);
  CHECK(info.max_workgroup_invocations >= 64);
  CHECK(info.max_shared_memory >= 16384);
  CHECK(info.subgroup_size >= 1);
  CHECK(!info.heaps.empty());
  std::string reason;
  CHECK(vulkan_available(&reason));
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu layer: buffers round-trip through staging and through mapping", "[gpu]") {
  VulkanContext* shared = test::gpu_test_context();
  if (!shared) return;
  ContextOptions staged_options;
  staged_options.validation = true;
  staged_options.force_staging = true;  // lavapipe's memory is host-visible: force the staging copies
  VulkanContext staged(staged_options);
  std::vector<uint32_t> data(1000);
  std::iota(data.begin(), data.end(), 7u);
  for (VulkanContext* ctx : {shared, &staged})
    for (MemoryUse use : {MemoryUse::DeviceLocal, MemoryUse::HostVisible}) {
      Buffer b(*ctx, 4096 * 4, use, "round trip");
      b.upload(data, 40);
      CHECK(b.download_vector<uint32_t>(1000, 40) == data);
      Buffer moved = std::move(b);
      CHECK(b.handle() == VK_NULL_HANDLE);
      CHECK(moved.download_vector<uint32_t>(3, 44) == std::vector<uint32_t>{8, 9, 10});
    }
  test::check_validation_clean(*shared);
  test::check_validation_clean(staged);
}

TEST_CASE("gpu layer: a dispatch past the workgroup-count limit is split in 2D and covers every element", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const ComputePipeline& p = ctx->pipeline(test_shaders::test_iota(), 1, sizeof(IotaPush));
  CHECK(p.invocations_per_group() == 64);
  const uint64_t n = uint64_t(ctx->info().max_workgroup_count[0]) * 64 + 100;
  Buffer out(*ctx, n * 4, MemoryUse::DeviceLocal, "iota");
  CommandRecorder rec(*ctx);
  rec.fill(out, 0xFFFFFFFFu);
  rec.barrier();
  rec.timestamp();
  rec.dispatch(p, {out}, IotaPush{uint32_t(n), 3, 1}, n);
  rec.timestamp();
  CHECK(rec.last_groups_y() == 2);
  rec.submit_and_wait();
  CHECK(rec.elapsed_ms() >= 0);
  const auto v = out.download_vector<uint32_t>(n);
  size_t wrong = 0;
  for (uint64_t i = 0; i < n; ++i) wrong += v[i] != uint32_t(i * 3 + 1);
  CHECK(wrong == 0);
  test::check_validation_clean(*ctx);
}

TEST_CASE("gpu layer: too large a buffer or binding is refused with the sizes in the message", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  uint64_t heap = 0;
  for (const auto& h : ctx->info().heaps) heap = std::max(heap, h.size);
  try {
    Buffer huge(*ctx, heap + (uint64_t(1) << 30), MemoryUse::DeviceLocal, "too large");
    FAIL("a buffer larger than every heap was allocated");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::Device);
    CHECK_THAT(e.what(), Catch::Contains("too large") && Catch::Contains("MiB"));
  }
  const uint64_t range = ctx->info().max_storage_buffer_range;
  if (range < ctx->info().max_memory_allocation_size && range + 256 <= heap / 2) {
    Buffer big(*ctx, range + 256, MemoryUse::DeviceLocal, "larger than one binding");
    const ComputePipeline& p = ctx->pipeline(test_shaders::test_iota(), 1, sizeof(IotaPush));
    CommandRecorder rec(*ctx);
    try {
      rec.dispatch(p, {big}, IotaPush{1, 1, 1}, 1);
      FAIL("a binding past maxStorageBufferRange was accepted");
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::Device);
      CHECK_THAT(e.what(), Catch::Contains("storage-buffer range"));
    }
  }
  CHECK_THROWS_AS([] { AIW_VK_CHECK(VK_ERROR_DEVICE_LOST); }(), VulkanError);
  test::check_validation_clean(*ctx);
}

TEST_CASE("vulkan layer: the context counts the device memory its buffers hold, and the peak", "[gpu]") {
  VulkanContext* ctx = test::gpu_test_context();
  if (!ctx) return;
  const uint64_t before = ctx->allocated_bytes();
  ctx->reset_peak_allocated();
  {
    Buffer a(*ctx, 1 << 20, MemoryUse::DeviceLocal, "test a");
    Buffer b(*ctx, 3 << 20, MemoryUse::HostVisible, "test b");
    CHECK(ctx->allocated_bytes() >= before + (4u << 20));
    Buffer moved = std::move(a);  // moving does not count twice
    CHECK(ctx->allocated_bytes() >= before + (4u << 20));
    CHECK(ctx->allocated_bytes() < before + (5u << 20));
  }
  CHECK(ctx->allocated_bytes() == before);
  CHECK(ctx->peak_allocated_bytes() >= before + (4u << 20));
  test::check_validation_clean(*ctx);
}
