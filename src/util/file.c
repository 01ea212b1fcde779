/* file.c: bounded, non-blocking reads of input files (see file.h). */
#define _POSIX_C_SOURCE 200809L
#include "util/file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

static int fail_errno(char *why, size_t whylen) {
  snprintf(why, whylen, "%s", strerror(errno));
  return -1;
}

/* "N bytes, more than the 4 MiB this file may have" (size < 0: a file that grew, size unknown). */
static int too_big(char *why, size_t whylen, long long size, size_t cap) {
  char have[40] = "", limit[40];
  if (size >= 0) snprintf(have, sizeof have, "%lld bytes, ", size);
  if (cap % (1u << 20) == 0) snprintf(limit, sizeof limit, "%zu MiB", cap >> 20);
  else snprintf(limit, sizeof limit, "%zu bytes", cap);
  snprintf(why, whylen, "%smore than the %s this file may have", have, limit);
  return -1;
}

/* Opens `path` without blocking and checks it is a regular file under the cap: an fd, or -1. */
static int open_checked(const char *path, size_t cap, size_t *size, char *why, size_t whylen) {
  const int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) return fail_errno(why, whylen);
  struct stat st;
  if (fstat(fd, &st) != 0) {
    fail_errno(why, whylen);
    close(fd);
    return -1;
  }
  if (!S_ISREG(st.st_mode)) {
    snprintf(why, whylen, "not a regular file (%s)", kind_of(st.st_mode));
    close(fd);
    return -1;
  }
  if ((unsigned long long)st.st_size > cap) {
    too_big(why, whylen, (long long)st.st_size, cap);
    close(fd);
    return -1;
  }
  *size = (size_t)st.st_size;
  return fd;
}

int file_check(const char *path, char *why, size_t whylen) {
  size_t size;
  const int fd = open_checked(path, FILE_READ_MAX, &size, why, whylen);
  if (fd < 0) return -1;
  close(fd);
  return 0;
}

/* Grows *data to hold cap + 1 bytes (the NUL); 0, or -1. */
static int grow(char **data, size_t cap) {
  char *grown = realloc(*data, cap + 1);
  if (!grown) return -1;
  *data = grown;
  return 0;
}

int file_read(const char *path, size_t max, char **buf, size_t *len, char *why, size_t whylen) {
  size_t size, used = 0;
  char *data = NULL;
  *buf = NULL;
  *len = 0;
  if (max > FILE_READ_MAX) max = FILE_READ_MAX;
  const int fd = open_checked(path, max, &size, why, whylen);
  if (fd < 0) return -1;
  /* One byte more than fstat said, to see a file that grows while it is read; such a file is
   * read on in doubling steps, and refused once it has more than the cap. */
  size_t cap = size + 1;
  int rc = grow(&data, cap) ? (snprintf(why, whylen, "out of memory"), -1) : 0;
  while (rc == 0) {
    const ssize_t n = read(fd, data + used, cap - used);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      rc = fail_errno(why, whylen);
    } else if (n == 0) {
      break;
    } else if ((used += (size_t)n) > max) {
      rc = too_big(why, whylen, -1, max);
    } else if (used == cap) {
      cap = cap > max / 2 ? max + 1 : 2 * cap;
      if (grow(&data, cap)) rc = (snprintf(why, whylen, "out of memory"), -1);
    }
  }
  close(fd);
  if (rc) {
    free(data);
    return -1;
  }
  data[used] = '\0';
  *buf = data;
  *len = used;
  return 0;
}

const char *file_excerpt(const char *text, size_t len, size_t max, char *buf, size_t size) {
  size_t o = 0, i = 0;
  if (size == 0) return buf;
  while (i < len && i < max) {
    const unsigned char c = (unsigned char)text[i];
    size_t n = c < 0x80 ? 1 : (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    for (size_t k = 1; n && k < n; k++) /* a whole, valid UTF-8 sequence, or one byte escaped */
      if (i + k >= len || ((unsigned char)text[i + k] & 0xC0) != 0x80) n = 0;
    if (n > 0 && i + n > max) break;
    const int printable = n > 1 || (n == 1 && c >= 0x20 && c != 0x7f);
    const size_t need = printable ? n : 4;
    if (o + need + 4 >= size) break;
    if (printable) memcpy(buf + o, text + i, n), o += n, i += n;
    else o += (size_t)snprintf(buf + o, size - o, "\\x%02X", c), i++;
  }
  if (i < len && o + 4 <= size) memcpy(buf + o, "...", 3), o += 3;
  buf[o] = '\0';
  return buf;
}
