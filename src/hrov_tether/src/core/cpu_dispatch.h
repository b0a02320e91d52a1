// Run-time CPU dispatch of the cable's hot loops (internal to hrov_tether_core), in the stack's one
// form (hrov_common/cpu_features.h): forces, computeAcceleration and dragForceBatch are each
// compiled for x86-64's baseline (SSE2) and for AVX2 under two names from one body, and the build
// is picked once when the library is loaded (kTetherAvx2). dragForceBatch's body is inlined
// (HROV_TETHER_INLINE) into its two builds; the cable's two builds are flattened (every call in
// the body inlined, as far as possible, into that build: always_inline alone left the callees out
// and measured about 8% slower than the former target_clones). AVX2 without FMA: no multiply-add
// is fused, so both builds round every operation the same way and give the same bits; only the
// vector width differs. Figures in hrov_tether/README.md "Performance".
#pragma once

#include "hrov_common/cpu_features.h"
#include "hrov_tether/hydrodynamics.h"

#define HROV_TETHER_INLINE inline __attribute__((always_inline))
#define HROV_TETHER_FLATTEN __attribute__((flatten))

namespace hrov_tether {
namespace detail {

/// hrov::cpuHasAvx2() at load (HROV_CPU_BASELINE=1 forces the baseline builds).
extern const bool kTetherAvx2;

void dragForceBatchBaseline(int n, const double* rx_x, const double* rx_y, const double* rx_z,
                            const double* vr_x, const double* vr_y, const double* vr_z,
                            const DragConstants& c, double* f_x, double* f_y, double* f_z);
HROV_TARGET_AVX2 void dragForceBatchAvx2(int n, const double* rx_x, const double* rx_y,
                                         const double* rx_z, const double* vr_x, const double* vr_y,
                                         const double* vr_z, const DragConstants& c, double* f_x,
                                         double* f_y, double* f_z);

}  // namespace detail
}  // namespace hrov_tether
