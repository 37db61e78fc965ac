// Proof that the firmware never allocates: every operator new and (through the linker's
// --wrap) malloc/calloc/realloc of this binary's statically linked code abort loudly while
// the firmware runs. The companion link-time check (check_firmware_symbols.cmake) shows the
// firmware libraries reference no allocator, exception or RTTI symbol at all.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "dct/hal/memory/memory_board.hpp"
#include "dct/tcu/application.hpp"
#include "test_frames.hpp"

namespace {
bool g_armed = false;
[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "FIRMWARE ALLOCATION: %s called while the firmware ran\n", what);
  std::abort();
}
}  // namespace

extern "C" {
void* __real_malloc(std::size_t);
void* __real_calloc(std::size_t, std::size_t);
void* __real_realloc(void*, std::size_t);
void* __wrap_malloc(std::size_t n) {
  if (g_armed) Fail("malloc");
  return __real_malloc(n);
}
void* __wrap_calloc(std::size_t n, std::size_t s) {
  if (g_armed) Fail("calloc");
  return __real_calloc(n, s);
}
void* __wrap_realloc(void* p, std::size_t n) {
  if (g_armed) Fail("realloc");
  return __real_realloc(p, n);
}
}

void* operator new(std::size_t n) {
  if (g_armed) Fail("operator new");
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n) {
  if (g_armed) Fail("operator new[]");
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
// The replacement pair is malloc/free by construction; GCC cannot see that through inlining.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace dct::tcu {
namespace {

hal::memory::MemoryBoard g_board;  // static storage: nothing on the heap, little on the stack

template <class A>
void RunFirmware() {
  g_board = hal::memory::MemoryBoard{};
  ASSERT_TRUE(test::StoreCalibration(g_board.nv));
  test::FrameFactory make{test::Frames::kSecured};
  make.noise = true;  // a launch: its signals move
  test::SensorValues v;
  v.brake = false;
  v.pedal = 0.5;
  v.engine_torque_Nm = 150;
  g_armed = true;
  Application<hal::memory::MemoryBoard, A> app(g_board);
  const hal::Status init = app.Init();
  for (std::uint64_t k = 0; k < 3000; ++k) {
    v.drum_rad_s = 190;
    v.shaft1_rad_s = static_cast<double>(k) * 0.07;  // slip closes: every phase runs
    v.shaft2_rad_s = v.shaft1_rad_s * 0.5767;
    v.engine_rad_s = v.drum_rad_s;           // plausible: engine and drum joined,
    v.output_rad_s = v.shaft1_rad_s / 3.78;  // the shafts geared to the output
    hal::IgnoreError(g_board.can.Deliver(make.Fast(v)));
    if (k % 10 == 8) hal::IgnoreError(g_board.can.Deliver(make.Engine(v)));
    if (k % 10 == 4) hal::IgnoreError(g_board.can.Deliver(make.Vehicle(v)));
    g_board.tick.Set(k * 1000);
    app.Poll();
    hal::CanFrame sent;
    while (hal::IsOk(g_board.can.TakeSent(sent))) {
    }
  }
  const Phase phase = app.phase();
  g_armed = false;
  EXPECT_EQ(init, hal::Status::kOk);
  EXPECT_EQ(phase, Phase::kLocked);  // it went through fill, slip and sync
  EXPECT_FALSE(app.fault_latched());
}

TEST(NoAllocation, FloatFirmwareRunsALaunchWithoutAllocating) {
  RunFirmware<FloatArith>();
}
TEST(NoAllocation, FixedFirmwareRunsALaunchWithoutAllocating) {
  RunFirmware<FixedArith>();
}

// The hooks are live: an allocation while armed dies loudly.
TEST(NoAllocationDeathTest, HooksFailLoudly) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        g_armed = true;
        int* volatile p = new int(1);
        (void)p;
      },
      "FIRMWARE ALLOCATION: operator new");
  EXPECT_DEATH(
      {
        g_armed = true;
        void* volatile p = std::malloc(16);
        (void)p;
      },
      "FIRMWARE ALLOCATION: malloc");
}

}  // namespace
}  // namespace dct::tcu
