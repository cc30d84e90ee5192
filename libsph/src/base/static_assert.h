/* static_assert.h - a compile-time assertion in C99 (C11's _Static_assert
 * is not available): a typedef of an array whose size is negative, a
 * compile error naming `name`, when cond is false. */
#ifndef SPH_STATIC_ASSERT_H
#define SPH_STATIC_ASSERT_H

#define SPH_STATIC_ASSERT(cond, name) typedef char sph_static_assert_##name[(cond) ? 1 : -1]

#endif
