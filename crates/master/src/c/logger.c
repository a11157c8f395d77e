/*
 * Variadic FMI 2 logger callback for the `master` crate.
 *
 * FMUs call `fmi2CallbackLogger` with a printf-style format and variadic arguments. Stable Rust
 * cannot define variadic functions, so this shim formats the message with vsnprintf and hands the
 * finished, NUL-terminated text to the Rust function `master_fmi2_log_message`, together with the
 * component environment pointer that identifies the instance.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* Implemented in Rust (src/fmu.rs). */
extern void master_fmi2_log_message(void *env, const char *instance_name, int status,
                                    const char *category, const char *message);

void master_fmi2_logger(void *env, const char *instance_name, int status, const char *category,
                        const char *format, ...) {
    char stack_buf[1024];
    va_list args;
    int needed;

    if (format == NULL) {
        master_fmi2_log_message(env, instance_name, status, category, "");
        return;
    }

    va_start(args, format);
    needed = vsnprintf(stack_buf, sizeof stack_buf, format, args);
    va_end(args);

    if (needed < 0) {
        /* Formatting failed: pass the raw format string on as plain text. */
        master_fmi2_log_message(env, instance_name, status, category, format);
        return;
    }
    if ((size_t)needed < sizeof stack_buf) {
        master_fmi2_log_message(env, instance_name, status, category, stack_buf);
        return;
    }

    {
        size_t size = (size_t)needed + 1;
        char *heap_buf = (char *)malloc(size);
        if (heap_buf == NULL) {
            /* Out of memory: deliver the truncated message rather than nothing. */
            master_fmi2_log_message(env, instance_name, status, category, stack_buf);
            return;
        }
        va_start(args, format);
        vsnprintf(heap_buf, size, format, args);
        va_end(args);
        master_fmi2_log_message(env, instance_name, status, category, heap_buf);
        free(heap_buf);
    }
}
