#pragma once
/// @file
/// How the solver's hot loops are compiled. A world's step is one large function once the
/// compiler has inlined its stages into it, and GCC then stops inlining there (its limits on a
/// function's stack frame and on the growth of the translation unit): a 3-vector's `+=` inside
/// a contact row's update became a call. A kernel marked RIGID_KERNEL is kept as a function of
/// its own and has everything it calls inlined into it, so its loop body is straight-line
/// arithmetic whatever the size of the program around it. Rounding is unchanged: inlining
/// moves no floating-point operation.

#if defined(__GNUC__) || defined(__clang__)
/// A hot kernel: its own function, with every call inside it inlined (the file comment).
#define RIGID_KERNEL __attribute__((noinline, flatten))
#else
#define RIGID_KERNEL
#endif
