/* thread_fail.so: LD_PRELOAD'ed into slung by tests/faults/run.sh, it makes pthread_create fail
 * with EAGAIN (as under a thread or memory limit) after FAIL_THREADS_AFTER successful calls
 * (0: every call fails; unset or negative: none fails). If FAIL_LOG is set, one line is
 * appended there for each refused call, so the test knows the fault really was injected. */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef int (*create_fn)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);

static int started;

int pthread_create(pthread_t* t, const pthread_attr_t* attr, void* (*fn)(void*), void* arg) {
  static create_fn real;
  if (!real) real = (create_fn)dlsym(RTLD_NEXT, "pthread_create");
  const char* e = getenv("FAIL_THREADS_AFTER");
  long allowed = e && *e ? atol(e) : -1;
  if (allowed >= 0) {
    int n = __atomic_fetch_add(&started, 1, __ATOMIC_SEQ_CST);
    if (n >= allowed) {
      const char* log = getenv("FAIL_LOG");
      if (log && *log) {
        char line[96];
        int len = snprintf(line, sizeof line, "thread_fail: pthread_create call %d refused\n", n + 1);
        int fd = open(log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
        if (fd >= 0) {
          if (len > 0 && write(fd, line, (size_t)len) < 0) { /* nothing to do */ }
          close(fd);
        }
      }
      return EAGAIN;
    }
  }
  return real(t, attr, fn, arg);
}
