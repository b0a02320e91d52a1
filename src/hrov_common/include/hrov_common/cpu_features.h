// Run-time CPU dispatch, one form for every package (issue 16; ROS-free, header-only).
//
// A hot function is compiled twice, once for x86-64's baseline and once with HROV_TARGET_AVX2
// (__attribute__((target("avx2")))), under two names; its caller picks one of the two from
// hrov::cpuHasAvx2(), queried once when the library is loaded (a static const bool). Preferred
// to target_clones (an ifunc per function): on the VQ codebook's search, clones measured
// 1.5-2.5x slower than this explicit form. AVX2 is used without FMA, so the two builds round
// every operation alike (GCC does not reorder floating-point sums without -ffast-math).
#pragma once

#include <cstdlib>
#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HROV_X86_DISPATCH 1
#define HROV_TARGET_AVX2 __attribute__((target("avx2")))
#else
#define HROV_X86_DISPATCH 0
#define HROV_TARGET_AVX2
#endif

namespace hrov {

/// True when the CPU running this process has AVX2 and the environment variable
/// HROV_CPU_BASELINE is not set to a non-empty value other than "0" (which forces the baseline
/// builds, to compare both on one machine). Evaluates the query each call: callers keep the
/// answer in a static const.
inline bool cpuHasAvx2() {
#if HROV_X86_DISPATCH
  const char* baseline = std::getenv("HROV_CPU_BASELINE");
  if (baseline && *baseline && std::strcmp(baseline, "0") != 0) return false;
  __builtin_cpu_init();  // safe in static initialisers that run before libgcc's constructor
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

}  // namespace hrov
