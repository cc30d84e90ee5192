/* message.h - formatting into a caller's optional error buffer. */
#ifndef SPH_MESSAGE_H
#define SPH_MESSAGE_H

#include <stddef.h>

/* vsnprintf into err when err is non-NULL and errlen > 0; else nothing
 * (the registries' table checks take such an optional buffer). */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
void message_set(char *err, size_t errlen, const char *fmt, ...);

#endif
