// Run-time CPU dispatch of the cable's hot loops (internal to hrov_tether_core).
//
// HROV_TETHER_HOT makes GCC build a function twice, for x86-64's baseline (SSE2) and for AVX2,
// and pick one when the library is loaded (target_clones, an ifunc). AVX2 without FMA: no
// multiply-add is fused, so both versions round every operation the same way (GCC does not
// reorder floating-point sums without -ffast-math) and give the same bits; only the vector
// width differs. Measured on the 1 ms, 6-element cable (tether_bench, one core): 3.12 ms per
// simulated second baseline, see hrov_tether/README.md "Performance" for the dispatched figure.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define HROV_TETHER_HOT __attribute__((target_clones("avx2", "default")))
#else
#define HROV_TETHER_HOT
#endif
