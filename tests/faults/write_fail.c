/* write_fail.so: LD_PRELOAD'ed into slung by tests/faults/run.sh, it makes writes to chosen
 * files fail with ENOSPC, as a full disk would, where no small tmpfs can be mounted.
 *
 *   FAIL_PATH_SUBSTR  files whose path contains this are watched (fds and FILE*s opened by
 *                     open, open64, openat, openat64, creat, fopen, fopen64, freopen; for
 *                     open(dir, O_TMPFILE) the path is the folder). Unset: nothing is watched.
 *   FAIL_ONLY_TMPFILE if 1, only files opened with O_TMPFILE (nameless temporaries, such as the
 *                     run's column store) are watched.
 *   FAIL_AFTER_BYTES  once more than this many bytes have been written to watched files (all
 *                     of them together), fwrite, fputs, fputc, fflush, fclose, write, pwrite
 *                     (and pwrite64, writev) on watched files fail with ENOSPC. The write that
 *                     crosses the limit is cut short at the limit (a short write). Default 0.
 *   FAIL_MODE         "write" (default): as above. "close": the bytes are counted but fwrite,
 *                     fputs and fputc succeed (into the stdio buffer); fflush and fclose fail
 *                     once over the limit, as when the data only reaches the disk on a flush.
 *                     "fclose": as "close", but fflush succeeds too: only fclose (and close)
 *                     fail, as on a file system that reports a full disk at close (NFS).
 *   FAIL_LOG          if set, a file to which one line is appended at the first injected
 *                     failure ("write_fail: FUNCTION failed fd N path P after B bytes"), so the
 *                     test knows the fault really was injected.
 *
 * fclose of a watched stream that fails still frees the stream (the real fclose runs) and then
 * reports EOF / ENOSPC. Thread-safe: the byte count is atomic. */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

#define MAX_FD 65536

static unsigned char watched[MAX_FD];
static long long written;                       /* bytes written to watched files */
static int failed_once;
static long long limit;
static const char* substr;
static int close_mode;
static int only_tmpfile;
static const char* log_path;

static ssize_t (*real_write)(int, const void*, size_t);
static ssize_t (*real_pwrite)(int, const void*, size_t, off_t);
static ssize_t (*real_pwrite64)(int, const void*, size_t, off64_t);
static ssize_t (*real_writev)(int, const struct iovec*, int);
static int (*real_open)(const char*, int, ...);
static int (*real_open64)(const char*, int, ...);
static int (*real_openat)(int, const char*, int, ...);
static int (*real_openat64)(int, const char*, int, ...);
static int (*real_creat)(const char*, mode_t);
static int (*real_close)(int);
static FILE* (*real_fopen)(const char*, const char*);
static FILE* (*real_fopen64)(const char*, const char*);
static FILE* (*real_freopen)(const char*, const char*, FILE*);
static size_t (*real_fwrite)(const void*, size_t, size_t, FILE*);
static int (*real_fputs)(const char*, FILE*);
static int (*real_fputc)(int, FILE*);
static int (*real_fflush)(FILE*);
static int (*real_fclose)(FILE*);

#define LOAD(name) real_##name = (__typeof__(real_##name))dlsym(RTLD_NEXT, #name)

__attribute__((constructor)) static void init(void) {
  LOAD(write); LOAD(pwrite); LOAD(pwrite64); LOAD(writev); LOAD(open); LOAD(open64);
  LOAD(openat); LOAD(openat64); LOAD(creat); LOAD(close); LOAD(fopen); LOAD(fopen64);
  LOAD(freopen); LOAD(fwrite); LOAD(fputs); LOAD(fputc); LOAD(fflush); LOAD(fclose);
  const char* s = getenv("FAIL_PATH_SUBSTR");
  substr = s && *s ? s : NULL;
  const char* b = getenv("FAIL_AFTER_BYTES");
  limit = b && *b ? atoll(b) : 0;
  const char* m = getenv("FAIL_MODE");
  close_mode = !m ? 0 : strcmp(m, "close") == 0 ? 1 : strcmp(m, "fclose") == 0 ? 2 : 0;
  const char* t = getenv("FAIL_ONLY_TMPFILE");
  only_tmpfile = t && strcmp(t, "1") == 0;
  const char* l = getenv("FAIL_LOG");
  log_path = l && *l ? l : NULL;
}

static void ensure(void) {
  if (!real_write) init();
}

static int matches(const char* path) { return substr && path && strstr(path, substr) != NULL; }

static void track(int fd, const char* path, int flags) {
  if (fd < 0 || fd >= MAX_FD) return;
  int tmpfile = (flags & __O_TMPFILE) == __O_TMPFILE;
  int w = matches(path) && (!only_tmpfile || tmpfile);
  __atomic_store_n(&watched[fd], (unsigned char)w, __ATOMIC_SEQ_CST);
}
static void untrack(int fd) {
  if (fd >= 0 && fd < MAX_FD) __atomic_store_n(&watched[fd], 0, __ATOMIC_SEQ_CST);
}
static int is_watched(int fd) {
  return fd >= 0 && fd < MAX_FD && __atomic_load_n(&watched[fd], __ATOMIC_SEQ_CST);
}
static int over(void) { return __atomic_load_n(&written, __ATOMIC_SEQ_CST) > limit; }

static void note(const char* fn, int fd) {
  if (__atomic_exchange_n(&failed_once, 1, __ATOMIC_SEQ_CST) || !log_path) return;
  char line[512], link[64], target[300];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  ssize_t n = readlink(link, target, sizeof target - 1);
  target[n > 0 ? n : 0] = 0;
  int len = snprintf(line, sizeof line, "write_fail: %s failed fd %d path %s after %lld bytes\n",
                     fn, fd, target, __atomic_load_n(&written, __ATOMIC_SEQ_CST));
  int lfd = real_open(log_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (lfd >= 0) {
    if (len > 0) real_write(lfd, line, (size_t)len);
    real_close(lfd);
  }
}

/* Takes n bytes out of the allowance: how many may really be written (n: all). */
static size_t allow(size_t n) {
  long long before = __atomic_fetch_add(&written, (long long)n, __ATOMIC_SEQ_CST);
  if (before + (long long)n <= limit) return n;
  /* Over: the count stays above the limit from now on. */
  long long left = limit - before;
  return left > 0 ? (size_t)left : 0;
}

static void set_error(FILE* f) {
#ifdef _IO_ERR_SEEN
  f->_flags |= _IO_ERR_SEEN;
#endif
}

/* ---- opening ---- */
#define NEEDS_MODE(flags) (((flags)&O_CREAT) != 0 || ((flags)&__O_TMPFILE) == __O_TMPFILE)

int open(const char* path, int flags, ...) {
  ensure();
  mode_t mode = 0;
  if (NEEDS_MODE(flags)) { va_list ap; va_start(ap, flags); mode = va_arg(ap, mode_t); va_end(ap); }
  int fd = real_open(path, flags, mode);
  track(fd, path, flags);
  return fd;
}
int open64(const char* path, int flags, ...) {
  ensure();
  mode_t mode = 0;
  if (NEEDS_MODE(flags)) { va_list ap; va_start(ap, flags); mode = va_arg(ap, mode_t); va_end(ap); }
  int fd = real_open64(path, flags, mode);
  track(fd, path, flags);
  return fd;
}
int openat(int dirfd, const char* path, int flags, ...) {
  ensure();
  mode_t mode = 0;
  if (NEEDS_MODE(flags)) { va_list ap; va_start(ap, flags); mode = va_arg(ap, mode_t); va_end(ap); }
  int fd = real_openat(dirfd, path, flags, mode);
  track(fd, path, flags);
  return fd;
}
int openat64(int dirfd, const char* path, int flags, ...) {
  ensure();
  mode_t mode = 0;
  if (NEEDS_MODE(flags)) { va_list ap; va_start(ap, flags); mode = va_arg(ap, mode_t); va_end(ap); }
  int fd = real_openat64(dirfd, path, flags, mode);
  track(fd, path, flags);
  return fd;
}
int creat(const char* path, mode_t mode) {
  ensure();
  int fd = real_creat(path, mode);
  track(fd, path, O_CREAT);
  return fd;
}
FILE* fopen(const char* path, const char* mode) {
  ensure();
  FILE* f = real_fopen(path, mode);
  if (f) track(fileno(f), path, 0);
  return f;
}
FILE* fopen64(const char* path, const char* mode) {
  ensure();
  FILE* f = real_fopen64(path, mode);
  if (f) track(fileno(f), path, 0);
  return f;
}
FILE* freopen(const char* path, const char* mode, FILE* old) {
  ensure();
  if (old) untrack(fileno(old));
  FILE* f = real_freopen(path, mode, old);
  if (f && path) track(fileno(f), path, 0);
  return f;
}

/* ---- closing ---- */
int close(int fd) {
  ensure();
  int was = is_watched(fd);
  untrack(fd);
  int r = real_close(fd);
  if (was && r == 0 && over() && close_mode) {
    note("close", fd);
    errno = ENOSPC;
    return -1;
  }
  return r;
}
int fclose(FILE* f) {
  ensure();
  int fd = f ? fileno(f) : -1;
  int was = is_watched(fd);
  if (was && over()) note("fclose", fd);
  untrack(fd);
  int r = real_fclose(f);
  if (was && over()) {
    errno = ENOSPC;
    return EOF;
  }
  return r;
}
int fflush(FILE* f) {
  ensure();
  if (f && close_mode != 2 && is_watched(fileno(f)) && over()) {
    note("fflush", fileno(f));
    set_error(f);
    errno = ENOSPC;
    return EOF;
  }
  return real_fflush(f);
}

/* ---- writing ---- */
size_t fwrite(const void* p, size_t size, size_t n, FILE* f) {
  ensure();
  if (size == 0 || n == 0 || !is_watched(fileno(f))) return real_fwrite(p, size, n, f);
  size_t bytes = size * n;
  if (close_mode) {
    allow(bytes);
    return real_fwrite(p, size, n, f);
  }
  size_t ok = allow(bytes);
  if (ok == bytes) return real_fwrite(p, size, n, f);
  size_t items = ok / size;
  size_t done = items ? real_fwrite(p, size, items, f) : 0;
  note("fwrite", fileno(f));
  set_error(f);
  errno = ENOSPC;
  return done;
}
int fputs(const char* s, FILE* f) {
  ensure();
  if (!is_watched(fileno(f))) return real_fputs(s, f);
  size_t len = strlen(s);
  return fwrite(s, 1, len, f) == len ? 1 : EOF;
}
int fputc(int c, FILE* f) {
  ensure();
  if (!is_watched(fileno(f))) return real_fputc(c, f);
  unsigned char ch = (unsigned char)c;
  return fwrite(&ch, 1, 1, f) == 1 ? ch : EOF;
}
ssize_t write(int fd, const void* p, size_t n) {
  ensure();
  if (!is_watched(fd) || n == 0 || close_mode) {
    if (close_mode && is_watched(fd)) allow(n);
    return real_write(fd, p, n);
  }
  size_t ok = allow(n);
  if (ok == n) return real_write(fd, p, n);
  note("write", fd);
  if (ok > 0) return real_write(fd, p, ok);
  errno = ENOSPC;
  return -1;
}
ssize_t pwrite(int fd, const void* p, size_t n, off_t off) {
  ensure();
  if (!is_watched(fd) || n == 0 || close_mode) {
    if (close_mode && is_watched(fd)) allow(n);
    return real_pwrite(fd, p, n, off);
  }
  size_t ok = allow(n);
  if (ok == n) return real_pwrite(fd, p, n, off);
  note("pwrite", fd);
  if (ok > 0) return real_pwrite(fd, p, ok, off);
  errno = ENOSPC;
  return -1;
}
ssize_t pwrite64(int fd, const void* p, size_t n, off64_t off) {
  ensure();
  if (!is_watched(fd) || n == 0 || close_mode) {
    if (close_mode && is_watched(fd)) allow(n);
    return real_pwrite64(fd, p, n, off);
  }
  size_t ok = allow(n);
  if (ok == n) return real_pwrite64(fd, p, n, off);
  note("pwrite64", fd);
  if (ok > 0) return real_pwrite64(fd, p, ok, off);
  errno = ENOSPC;
  return -1;
}
ssize_t writev(int fd, const struct iovec* iov, int cnt) {
  ensure();
  if (!is_watched(fd) || close_mode) return real_writev(fd, iov, cnt);
  size_t n = 0;
  for (int i = 0; i < cnt; ++i) n += iov[i].iov_len;
  if (allow(n) == n) return real_writev(fd, iov, cnt);
  note("writev", fd);
  errno = ENOSPC;
  return -1;
}
