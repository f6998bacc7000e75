#pragma once
// Programming-error checks, always on (also in release builds). A failed check is a bug in
// shearwall, not bad input: it prints the condition, both values where there are two, and
// the source location, then aborts. User-fixable problems throw sw::Error instead.

#include <sstream>
#include <string>

namespace sw::detail {
[[noreturn]] void checkFailed(const char* file, int line, const std::string& message);

template <class A, class B>
[[noreturn]] void checkOpFailed(const char* file, int line, const char* expr, const A& a,
                                const B& b) {
  std::ostringstream out;
  out << expr << " (" << a << " vs " << b << ")";
  checkFailed(file, line, out.str());
}
}  // namespace sw::detail

#define SW_CHECK(cond)                                                 \
  do {                                                                 \
    if (!(cond)) ::sw::detail::checkFailed(__FILE__, __LINE__, #cond); \
  } while (0)

#define SW_CHECK_OP(a, op, b)                                                                 \
  do {                                                                                        \
    const auto& swCheckA = (a);                                                               \
    const auto& swCheckB = (b);                                                               \
    if (!(swCheckA op swCheckB))                                                              \
      ::sw::detail::checkOpFailed(__FILE__, __LINE__, #a " " #op " " #b, swCheckA, swCheckB); \
  } while (0)

#define SW_CHECK_EQ(a, b) SW_CHECK_OP(a, ==, b)
#define SW_CHECK_NE(a, b) SW_CHECK_OP(a, !=, b)
#define SW_CHECK_LT(a, b) SW_CHECK_OP(a, <, b)
#define SW_CHECK_LE(a, b) SW_CHECK_OP(a, <=, b)
#define SW_CHECK_GE(a, b) SW_CHECK_OP(a, >=, b)
