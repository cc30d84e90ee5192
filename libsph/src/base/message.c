/*
 * message.c - formatting into a caller's optional error buffer.
 */
#include <stdarg.h>
#include <stdio.h>
#include "base/message.h"

void message_set(char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    if (!err || errlen == 0)
        return;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}
