// Forces inlining of the small per-contact functions into the force loop.
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define GRANJAM_INLINE inline __attribute__((always_inline))
#else
#define GRANJAM_INLINE inline
#endif
