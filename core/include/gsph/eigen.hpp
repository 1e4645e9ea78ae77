// Eigen (Core, LU) as gsph includes it. With -O3, GCC 12 reports false -Wmaybe-uninitialized and
// -Warray-bounds inside Eigen 3.4's own code (FullPivLU's threshold copied by inverse(), the
// condition estimator's sign vector, packet loads of dynamic blocks of fixed-size vectors). Eigen
// is a system include, but these warnings are issued after inlining, where GCC does not filter
// system headers; the pragmas below cover only the Eigen lines included here, so gsph's own code
// keeps both warnings. Include this, not <Eigen/...>, before any other Eigen header.
#pragma once
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Warray-bounds"
#endif
#include <Eigen/Core>
#include <Eigen/LU>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
