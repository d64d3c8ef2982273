#pragma once
// One loop compiled for AVX-512, AVX2 and the baseline ISA, the clone picked by the CPU at load
// time (GCC's target_clones). For loops whose lanes are each their own element's operations
// in their own order (no reassociation; -ffp-contract=off: no fused multiply-add), so the
// vector width cannot change a bit. The MLP block kernels pick their width themselves
// (mlp.cpp: STINR_CPU_VECTOR_LANES can narrow it for tests).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define STINR_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define STINR_VECTOR_CLONES
#endif
