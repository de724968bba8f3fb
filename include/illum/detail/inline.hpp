// ILLUM_ALWAYS_INLINE: the small lane operations the shading kernels are built from (select,
// max, positive_part, dot products, the fast pow's steps, ...) are inlined whatever the
// compiler's inlining budget. At GCC 12's default limits a 16-lane kernel with 8 lights called
// them out of line, passing every batch through memory (kernel_bench: about 2x slower).
#pragma once

#if defined(__GNUC__) || defined(__clang__)
#define ILLUM_ALWAYS_INLINE [[gnu::always_inline]] inline
// the same for a lambda: [&]() ILLUM_LAMBDA_INLINE { ... }
#define ILLUM_LAMBDA_INLINE __attribute__((always_inline))
// a function into which everything it calls is inlined (the whole call tree)
#define ILLUM_FLATTEN [[gnu::flatten]]
#else
#define ILLUM_ALWAYS_INLINE inline
#define ILLUM_LAMBDA_INLINE
#define ILLUM_FLATTEN
#endif
